# From flagged nodes or vertices to segments: blobs of the octree's voxels, Euclidean clusters
# of flagged mesh vertices (analysis.residual, analysis.curvature), segment sets.
find_package(PCL 1.12 REQUIRED COMPONENTS segmentation)
dingdent_module(NAME segmentation SOURCES src/blob_segmentation.cpp src/segment_set.cpp src/vertex_clusters.cpp
                DEPENDS dingdent::analysis dingdent::geometry dingdent::common PCL)
target_link_libraries(dingdent_segmentation PUBLIC ${PCL_SEGMENTATION_LIBRARIES})
