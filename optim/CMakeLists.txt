# adam_optim: the tree GA, NLopt refinement and the evaluation farm (later issues).
