# Tests of the rigid-geometry layer. The oracles (brute force, CGAL's inside test) link
# CGAL directly; the code under test is reached through anvil::geometry only.
find_package(Threads REQUIRED)
anvil_add_test(geometry_query_test
  SOURCES mesh_query_test.cpp
  LIBS anvil::geometry CGAL::CGAL Threads::Threads)
anvil_add_test(geometry_import_test
  SOURCES mesh_import_test.cpp
  LIBS anvil::geometry fmt::fmt)
anvil_add_test(geometry_analytic_test
  SOURCES analytic_test.cpp
  LIBS anvil::geometry)
anvil_add_test(geometry_slice_test
  SOURCES slice_test.cpp
  LIBS anvil::geometry)
anvil_add_test(geometry_motion_solid_test
  SOURCES motion_solid_test.cpp
  LIBS anvil::geometry)
anvil_add_benchmark(bench_geometry_queries
  SOURCES bench_queries.cpp
  LIBS anvil::geometry CGAL::CGAL)
anvil_add_test(geometry_mesh_surface_test
  SOURCES mesh_surface_test.cpp
  LIBS anvil::geometry)
anvil_add_test(geometry_meshes_test
  SOURCES meshes_test.cpp
  LIBS anvil::geometry)

# `anvil mesh` on the committed meshes: the report, a query as JSON, and a refused file.
add_test(NAME geometry_cli_mesh_report
  COMMAND anvil mesh ${PROJECT_SOURCE_DIR}/meshes/wave_surface.obj --units mm)
set_tests_properties(geometry_cli_mesh_report PROPERTIES
  PASS_REGULAR_EXPRESSION "surface: 4804 triangles, 2404 vertices, closed.*bounds: \\(-0.3, -0.06, -0.05\\)")
add_test(NAME geometry_cli_mesh_query_2d
  COMMAND anvil mesh ${PROJECT_SOURCE_DIR}/meshes/v_wedge.obj --units mm --dimension 2 --query 0,-0.01,0)
set_tests_properties(geometry_cli_mesh_query_2d PROPERTIES
  PASS_REGULAR_EXPRESSION "\"feature\":\"vertex\",\"signed_distance\":-0.01,\"normal\":\\[0,1,0\\]")
add_test(NAME geometry_cli_mesh_missing_file COMMAND anvil mesh no_such_mesh.stl)
set_tests_properties(geometry_cli_mesh_missing_file PROPERTIES WILL_FAIL TRUE)
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/cube_queries.txt "# x y z in metres\n0.06,0,0\n\n0 0 0.01\n")
add_test(NAME geometry_cli_mesh_query_file
  COMMAND anvil mesh ${PROJECT_SOURCE_DIR}/meshes/cube.obj --units mm --query-file ${CMAKE_CURRENT_BINARY_DIR}/cube_queries.txt)
set_tests_properties(geometry_cli_mesh_query_file PROPERTIES
  PASS_REGULAR_EXPRESSION "\"feature\":\"face\",\"signed_distance\":0.00999[0-9]*,\"normal\":\\[1,0,0\\]}\n.*\"signed_distance\":-0.04")
anvil_add_test(geometry_distance_grid_test
  SOURCES distance_grid_test.cpp
  LIBS anvil::geometry)
anvil_add_test(geometry_cad_import_test
  SOURCES cad_import_test.cpp
  LIBS anvil::geometry)
# `anvil mesh` on a STEP part: what the B-rep holds, the tessellation's distance to it, closed.
add_test(NAME geometry_cli_mesh_step_report
  COMMAND anvil mesh ${PROJECT_SOURCE_DIR}/meshes/die.step --deflection 0.0001)
set_tests_properties(geometry_cli_mesh_step_report PROPERTIES
  PASS_REGULAR_EXPRESSION "B-rep: 1 solids, 1 shells, 10 faces, file unit millimetre\ntessellation: deflection 0.0001 m, angle 20 deg: largest distance to the B-rep [0-9.]+e-05 m.*surface: [0-9]+ triangles, [0-9]+ vertices, closed")
