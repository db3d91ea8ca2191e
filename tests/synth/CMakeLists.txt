dingdent_test(NAME synth
  SOURCES test_random.cpp test_deformation.cpp test_panel_surface.cpp test_scanner_model.cpp
          test_range_grid.cpp test_scene_generator.cpp test_scene_spec_loader.cpp test_synth_cli.cpp
          test_model_height_field.cpp test_corpus.cpp test_real_scan_injection.cpp
  LIBS dingdent::synth dingdent::evaluation dingdent::io yaml-cpp dingdent_pcl)
