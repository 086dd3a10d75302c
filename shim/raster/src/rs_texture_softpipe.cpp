// Issue 19: softpipe's texture sampling and texture environment (ffshim/texture.h).
#include "ffshim/texture.h"

namespace ffshim {} // namespace ffshim
