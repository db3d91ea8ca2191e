- type: filters.voxel_grid
  leaf: 0.5
  tag: vox
- type: filters.normals
  inputs: vox
#set vox.leaf=[1,2]
#set filters.normals.radius_factor=3
