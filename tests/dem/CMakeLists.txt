burrow_add_test(contact_test SOURCES contact_test.cpp LIBS burrow::dem)
burrow_add_test(engine_test SOURCES engine_test.cpp LIBS burrow::dem)
burrow_add_test(bed_test SOURCES bed_test.cpp LIBS burrow::dem)
burrow_add_test(dem_stress_test SOURCES dem_stress_test.cpp LIBS burrow::dem)
