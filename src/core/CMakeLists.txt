# adam_core: the robot model and the Adam script (lexer, parser, expansion, writer).
add_library(adam_core
  model/source_location.cpp
  model/robot_spec.cpp
  script/lexer.cpp
  script/parser.cpp
  script/expand.cpp
  script/writer.cpp
)
target_include_directories(adam_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                      PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_features(adam_core PUBLIC cxx_std_20)
