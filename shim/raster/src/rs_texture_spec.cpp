// Issue 19: spec's texture sampling and texture environment (ffshim/texture.h).
#include "ffshim/texture.h"

namespace ffshim {} // namespace ffshim
