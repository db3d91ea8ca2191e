name: ÿÿÿÿÿÿÿÿÿÿc
description: d
pipeline:
  - type: filters.crop_box
    min: [0, 0,-10]
    max: [1, 1, 10]
  - type: writers.ply
    filename: a.ply
#set filters.crop_box.min=0,]0pppppppppppppppppp0,0,0
