// The automatic threshold on synthetic panels with dents of known place and size.
#include <gtest/gtest.h>
#include "dingdent/analysis/octree_analysis.h"
#include "synthetic_panels.h"
