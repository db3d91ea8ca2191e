dingdent_module(NAME classification SOURCES src/plane_fit.cpp src/reference_surface.cpp src/deformation_classifier.cpp src/deformation_regions.cpp src/deformation_bounds.cpp src/certainty_model.cpp src/certainty_fit.cpp
  DEPENDS dingdent::segmentation dingdent::report dingdent::geometry dingdent::common)
