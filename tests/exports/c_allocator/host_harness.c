/* Host harness of the generated C allocator (tests/exports/c_allocator_test.cpp): reads demands t
 * (6 DODECA_REALs each, native binary) from argv[1] and allocates each with dodeca_allocate_wls
 * (one state carried from call to call, as in a control loop) and dodeca_allocate_matrix. Writes to
 * argv[2], per demand: the WLS u (DODECA_N_ROTORS reals), its working set (DODECA_N_ROTORS signed
 * chars), its result (a 32-bit int) and the matrix method's u (DODECA_N_ROTORS reals). */
#include <stdio.h>

#include "dodeca_allocator.h"

int main(int argc, char** argv) {
  FILE* in;
  FILE* out;
  DODECA_REAL t[6], u[DODECA_N_ROTORS], um[DODECA_N_ROTORS];
  dodeca_wls_state s;
  if (argc != 3) return 2;
  in = fopen(argv[1], "rb");
  out = fopen(argv[2], "wb");
  if (!in || !out) return 3;
  dodeca_wls_init(&s);
  while (fread(t, sizeof t, 1, in) == 1) {
    const int r = dodeca_allocate_wls(t, u, &s); /* int is 32 bits on the hosts dodeca builds on */
    dodeca_allocate_matrix(t, um);
    if (fwrite(u, sizeof u, 1, out) != 1 || fwrite(s.working_set, sizeof s.working_set, 1, out) != 1 ||
        fwrite(&r, sizeof r, 1, out) != 1 || fwrite(um, sizeof um, 1, out) != 1)
      return 4;
  }
  fclose(in);
  return fclose(out) == 0 ? 0 : 5;
}
