# Label "unit-threads" (one label: gtest_discover_tests passes only one): the unit tests of code
# that runs on several threads, which the ThreadSanitizer pass runs (scripts/test.sh --tsan);
# `ctest -L unit` matches them too.
wheelwear_add_test(units_test SOURCES units_test.cc LIBS wheelwear_sim LABELS unit)
wheelwear_add_test(base_cores_test SOURCES base_cores_test.cc LIBS wheelwear_base LABELS unit)
wheelwear_add_test(storage_database_test SOURCES storage_database_test.cc
  LIBS wheelwear_storage SQLite::SQLite3 LABELS unit-threads)
wheelwear_add_test(contact_hertz_test SOURCES contact_hertz_test.cc LIBS wheelwear_sim LABELS unit)
wheelwear_add_test(contact_kalker_test SOURCES contact_kalker_test.cc LIBS wheelwear_sim LABELS unit)
wheelwear_add_test(contact_fastsim_test SOURCES contact_fastsim_test.cc LIBS wheelwear_sim LABELS unit)
wheelwear_add_test(contact_exact_test SOURCES contact_exact_test.cc LIBS wheelwear_sim LABELS unit)
wheelwear_add_test(contact_exact_correction_test SOURCES contact_exact_correction_test.cc LIBS wheelwear_sim
  LABELS unit)
wheelwear_add_test(kik_piotrowski_test SOURCES kik_piotrowski_test.cc LIBS wheelwear_sim LABELS unit)
wheelwear_add_test(profile_test SOURCES profile_test.cc LIBS wheelwear_sim LABELS unit)
wheelwear_add_test(route_test SOURCES route_test.cc LIBS wheelwear_sim LABELS unit)
wheelwear_add_test(measures_test SOURCES measures_test.cc LIBS wheelwear_sim LABELS unit)
wheelwear_add_test(curving_test SOURCES curving_test.cc LIBS wheelwear_sim LABELS unit)
wheelwear_add_test(gauge_test SOURCES gauge_test.cc LIBS wheelwear_sim LABELS unit)
wheelwear_add_test(geometry_test SOURCES geometry_test.cc LIBS wheelwear_sim LABELS unit)
wheelwear_add_test(dynamics_test SOURCES dynamics_test.cc LIBS wheelwear_sim Eigen3::Eigen
  LABELS unit)
wheelwear_add_test(wear_test SOURCES wear_test.cc LIBS wheelwear_sim LABELS unit)
wheelwear_add_test(wear_laws_test SOURCES wear_laws_test.cc LIBS wheelwear_sim LABELS unit)
wheelwear_add_test(life_test SOURCES life_test.cc LIBS wheelwear_sim LABELS unit)
wheelwear_add_test(life_threads_test SOURCES life_threads_test.cc LIBS wheelwear_sim
  LABELS unit-threads)
wheelwear_add_test(life_checkpoint_test SOURCES life_checkpoint_test.cc LIBS wheelwear_sim
  LABELS unit-threads)
wheelwear_add_test(storage_stores_test SOURCES storage_stores_test.cc
  LIBS wheelwear_storage LABELS unit-threads)
wheelwear_add_test(slurm_parse_test SOURCES slurm_test.cc LIBS wheelwear_server LABELS unit)
wheelwear_add_test(server_auth_test SOURCES server_auth_test.cc LIBS wheelwear_server wheelwear_base
  LABELS unit-threads)
wheelwear_add_test(storage_codec_test SOURCES storage_codec_test.cc
  LIBS wheelwear_storage SQLite::SQLite3 LABELS unit)
wheelwear_add_test(storage_crash_test SOURCES storage_crash_test.cc
  LIBS wheelwear_storage SQLite::SQLite3 LABELS unit-threads)
wheelwear_add_test(storage_writer_test SOURCES storage_writer_test.cc
  LIBS wheelwear_storage LABELS unit-threads)
wheelwear_add_test(test_data_test SOURCES test_data_test.cc LABELS unit)
wheelwear_add_test(profile_formats_test SOURCES profile_formats_test.cc LIBS wheelwear_sim LABELS unit)
wheelwear_add_test(wheel_rail_forces_test SOURCES wheel_rail_forces_test.cc LIBS wheelwear_sim Eigen3::Eigen LABELS unit)
wheelwear_add_test(patches_test SOURCES patches_test.cc LIBS wheelwear_sim Eigen3::Eigen LABELS unit)
wheelwear_add_test(non_hertz_dynamics_test SOURCES non_hertz_dynamics_test.cc LIBS wheelwear_sim LABELS unit)
wheelwear_add_test(wheelset_contact_test SOURCES wheelset_contact_test.cc LIBS wheelwear_api LABELS unit)
wheelwear_add_test(own_profiles_test SOURCES own_profiles_test.cc LIBS wheelwear_api LABELS unit)
wheelwear_add_test(presets_test SOURCES presets_test.cc LIBS wheelwear_api LABELS unit)
wheelwear_add_test(life_spec_test SOURCES life_spec_test.cc LIBS wheelwear_api LABELS unit)
wheelwear_add_test(wear_depth_messages_test SOURCES wear_depth_messages_test.cc
  LIBS wheelwear_api LABELS unit)
wheelwear_add_test(event_hub_test SOURCES event_hub_test.cc LIBS wheelwear_server LABELS unit-threads)
wheelwear_add_test(server_pieces_test SOURCES server_pieces_test.cc LIBS wheelwear_server
  wheelwear_api LABELS unit-threads)
wheelwear_add_test(job_manager_test SOURCES job_manager_test.cc LIBS wheelwear_server LABELS unit-threads)
