# adam_geometry: placement (Eigen), FCL validation, CGAL descriptors. Depends on adam_core.
# CGAL is confined to descriptors.cpp (it compiles slowly); FCL to validation.cpp.
add_library(adam_geometry
  placement.cpp
  validation.cpp
  descriptors.cpp
  morphology.cpp
  geometry_json.cpp
)
target_include_directories(adam_geometry PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                          PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(adam_geometry
  PUBLIC adam_core Eigen3::Eigen nlohmann_json::nlohmann_json
  PRIVATE fcl CGAL::CGAL)
