# Google Benchmark programs (not tests). Run them with `adam bench` or directly.
