burrow_add_test(observables_test SOURCES observables_test.cpp LIBS burrow::calibration)
burrow_add_test(comparison_test SOURCES comparison_test.cpp LIBS burrow::study)
burrow_add_test(study_paper_test SOURCES study_paper_test.cpp LIBS burrow::study)
burrow_add_test(rom_vs_dem_test SOURCES rom_vs_dem_test.cpp LIBS burrow::study)
