include(GoogleTest)
add_subdirectory(common)
add_subdirectory(rom)
add_subdirectory(dem)
add_subdirectory(calibration)
add_subdirectory(study)
add_subdirectory(cli)
if(BURROW_PYTHON)
  add_subdirectory(python)
endif()

# The layers, enforced by the include roots (burrow_include_root): a DEM source that includes the
# ROM does not compile, while the same source without that include does (the control: the failure
# is the layer's, not a broken command).
set(layer_dir ${CMAKE_CURRENT_BINARY_DIR}/layers)
file(MAKE_DIRECTORY ${layer_dir})
file(WRITE ${layer_dir}/dem_alone.cpp "#include \"dem_reference/engine.h\"\nint main() { return 0; }\n")
file(WRITE ${layer_dir}/dem_includes_rom.cpp "#include \"dem_reference/engine.h\"\n#include \"rom/cycle.h\"\nint main() { return 0; }\n")
set(layer_flags -std=c++20 -fsyntax-only -I${PROJECT_BINARY_DIR}/include/burrow_dem
    -I${PROJECT_BINARY_DIR}/include/burrow_common)
add_test(NAME Layers.DemCompilesWithItsOwnAndCommonHeaders
         COMMAND ${CMAKE_CXX_COMPILER} ${layer_flags} ${layer_dir}/dem_alone.cpp)
add_test(NAME Layers.DemCannotIncludeTheRom
         COMMAND ${CMAKE_CXX_COMPILER} ${layer_flags} ${layer_dir}/dem_includes_rom.cpp)
set_tests_properties(Layers.DemCannotIncludeTheRom PROPERTIES WILL_FAIL TRUE)

# scripts/dem_reference_set.sh saves an unfinished member and restores it on a machine without out/
# or the bed cache (a stub plays burrow dem)
add_test(NAME Scripts.DemReferenceSetKeepsAnUnfinishedMemberAcrossMachines
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scripts/dem_reference_set_test.sh)
