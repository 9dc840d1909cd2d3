// The parent project's own program (configured, not built, by the subproject test).
#include "dodeca/config/builtins.hpp"

int main() { return dodeca::builtin("quadrotor").size() == 4 ? 0 : 1; }
