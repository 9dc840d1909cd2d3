// The generated C allocator: the configuration's data as static const arrays and the two
// real-time allocators of the library, transcribed to C99 (c_allocator.hpp).
#include "dodeca/io/c_allocator.hpp"

#include <Eigen/SVD>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <sstream>

#include "dodeca/config/config_io.hpp"
#include "dodeca/dynamics/vehicle_model.hpp"
#include "dodeca/status.hpp"
#include "dodeca/tolerances.hpp"

namespace dodeca::io {
namespace {

/// Numbers per line in the data arrays.
constexpr int kPerLine = 6;

/// How the two builds spell their real type, literals and <math.h> functions.
struct Precision {
  const char* real;    ///< float | double
  const char* suffix;  ///< literal suffix: f | (none)
  const char* sqrt;
  const char* fabs;
  const char* max;     ///< the largest finite value, as a literal
  int digits;          ///< significant digits that reproduce the value exactly (9 | 17)
};
constexpr Precision kFloat{"float", "f", "sqrtf", "fabsf", "3.40282347e+38f", 9};
constexpr Precision kDouble{"double", "", "sqrt", "fabs", "1.7976931348623157e+308", 17};

/// A literal of the build's type: the value rounded to it first, then printed with enough digits
/// to reproduce it, with a decimal point so that it is a floating literal.
std::string lit(double v, const Precision& p) {
  const double r = p.digits == 9 ? static_cast<double>(static_cast<float>(v)) : v;
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.*g", p.digits, r);
  std::string s = buf;
  if (s.find_first_of(".e") == std::string::npos) s += ".0";
  return s + p.suffix;
}

/// A C initialiser list of `v`, kPerLine numbers a line at `indent`.
template <class V>
std::string list(const V& v, const Precision& p, const std::string& indent) {
  std::string s = "{";
  for (Eigen::Index i = 0; i < v.size(); ++i) {
    if (i % kPerLine == 0 && v.size() > kPerLine) s += "\n" + indent + "  ";
    s += lit(v(i), p);
    if (i + 1 < v.size()) s += (i % kPerLine == kPerLine - 1 && v.size() > kPerLine) ? "," : ", ";
  }
  if (v.size() > kPerLine) s += "\n" + indent;
  return s + "}";
}

/// Rows of `m` as a 2-D initialiser.
std::string rows(const MatrixX& m, const Precision& p) {
  std::string s = "{\n";
  for (Eigen::Index r = 0; r < m.rows(); ++r) {
    s += "  " + list(VectorX(m.row(r).transpose()), p, "  ");
    s += r + 1 < m.rows() ? ",\n" : "\n";
  }
  return s + "}";
}

/// Text safe inside a C block comment (user text: configuration names).
std::string comment_text(const std::string& in) {
  std::string s;
  for (std::size_t i = 0; i < in.size(); ++i) {
    const unsigned char ch = static_cast<unsigned char>(in[i]);
    if (ch < 0x20 || ch == 0x7f) s += ' ';
    else if (ch == '*' && i + 1 < in.size() && in[i + 1] == '/') s += "* ";
    else if (ch == '/' && i + 1 < in.size() && in[i + 1] == '*') s += "/ ";
    else s += static_cast<char>(ch);
  }
  return s;
}

/// Replaces the build's placeholders: @R (real type), @F (literal suffix), @SQRT, @FABS, @MAX.
std::string specialise(std::string text, const Precision& p) {
  const std::pair<const char*, const char*> subs[] = {
      {"@SQRT", p.sqrt}, {"@FABS", p.fabs}, {"@MAX", p.max}, {"@R", p.real}, {"@F", p.suffix}};
  for (const auto& [key, value] : subs) {
    const std::string k = key;
    for (std::size_t pos = text.find(k); pos != std::string::npos; pos = text.find(k, pos)) {
      text.replace(pos, k.size(), value);
      pos += std::string(value).size();
    }
  }
  return text;
}

/// Orthonormal basis K (dof × 6, as rows) of range(W M): the unit vectors of the non-zero rows when
/// those are exactly dof (4DOF vehicles: f_x and f_y vanish), else leading left singular vectors.
MatrixX range_basis(const MatrixX& WM, int dof) {
  std::vector<int> nonzero;
  for (int r = 0; r < 6; ++r)
    if (WM.row(r).cwiseAbs().maxCoeff() > 0.0) nonzero.push_back(r);
  MatrixX K = MatrixX::Zero(dof, 6);
  if (static_cast<int>(nonzero.size()) == dof) {
    for (int j = 0; j < dof; ++j) K(j, nonzero[static_cast<std::size_t>(j)]) = 1.0;
    return K;
  }
  const Eigen::JacobiSVD<MatrixX> svd(WM, Eigen::ComputeFullU);
  return svd.matrixU().leftCols(dof).transpose();
}

// The algorithm, common to both builds. Placeholders: see specialise().
constexpr const char* kCode = R"(
/* ---------------------------------------------------------------------------------------------- */

void dodeca_hover(@R u_h[DODECA_N_ROTORS], @R t_h[6]) {
  int i;
  for (i = 0; i < DODECA_N_ROTORS; ++i) u_h[i] = dodeca_u_hover[i];
  for (i = 0; i < 6; ++i) t_h[i] = dodeca_t_hover[i];
}

void dodeca_wrench(const @R u[DODECA_N_ROTORS], @R t[6]) {
  int i, k;
  for (k = 0; k < 6; ++k) {
    @R s = 0.0@F;
    for (i = 0; i < DODECA_N_ROTORS; ++i) s += dodeca_M_tt[k][i] * u[i];
    t[k] = s;
  }
}

void dodeca_wrench_from_frd(const @R t_frd[6], @R t[6]) {
  t[0] = t_frd[0];
  t[1] = -t_frd[1];
  t[2] = -t_frd[2];
  t[3] = t_frd[3];
  t[4] = -t_frd[4];
  t[5] = -t_frd[5];
}

/* The matrix method with thrust-priority a-posteriori scaling (Section III.A; the library's
 * sim::MatrixAllocator): with t_b = t^h except f_z = t's (the thrust part),
 *   u = u^h + C (t_b - t^h) + lambda C (t - t_b),
 * lambda the largest value in [0, 1] that keeps each u_i inside [u_min, u_max] from its thrust part
 * clipped to the box; then u is clipped. */
void dodeca_allocate_matrix(const @R t[6], @R u[DODECA_N_ROTORS]) {
  @R dt[6];
  const @R dfz = t[2] - dodeca_t_hover[2];
  @R lambda = 1.0@F;
  int i, k;
  for (k = 0; k < 6; ++k) dt[k] = k == 2 ? 0.0@F : t[k] - dodeca_t_hover[k];
  for (i = 0; i < DODECA_N_ROTORS; ++i) {
    @R b = dodeca_u_hover[i] + dodeca_C[i][2] * dfz;
    @R d = 0.0@F;
    for (k = 0; k < 6; ++k) d += dodeca_C[i][k] * dt[k];
    u[i] = b; /* the thrust part, for the second pass */
    if (b > dodeca_u_max) b = dodeca_u_max;
    if (b < dodeca_u_min) b = dodeca_u_min;
    if (d > 0.0@F && b + d > dodeca_u_max) {
      const @R l = (dodeca_u_max - b) / d;
      if (l < lambda) lambda = l;
    }
    if (d < 0.0@F && b + d < dodeca_u_min) {
      const @R l = (dodeca_u_min - b) / d;
      if (l < lambda) lambda = l;
    }
  }
  if (lambda < 0.0@F) lambda = 0.0@F;
  for (i = 0; i < DODECA_N_ROTORS; ++i) {
    @R d = 0.0@F, v;
    for (k = 0; k < 6; ++k) d += dodeca_C[i][k] * dt[k];
    v = u[i] + lambda * d;
    if (v > dodeca_u_max) v = dodeca_u_max;
    if (v < dodeca_u_min) v = dodeca_u_min;
    u[i] = v;
  }
}

/* ---------------------------------------------------------------------------------------------- */
/* Box-constrained weighted least squares, the real-time form of the allocation (the library's
 * allocation::WlsAllocator, docs/allocation.md):
 *   minimise gamma |A u - tv|^2 + |u - u^h|^2  subject to  u_min <= u <= u_max,
 * A = K^T W_v M_tt / sigma_max (DOF x n, a_i its column i), tv = K^T W_v t / sigma_max, by a primal
 * active-set method (Haerkegaard 2002) warm-started from the caller's working set W (inputs held at
 * a bound; F the free ones). With r = tv - A u^h - d, d = sum_W a_i (b_i - u^h_i), the subproblem is
 *   minimise gamma |A_F delta - r|^2 + |delta|^2,  u_F = u^h_F + delta.
 * The library solves it through N = A_F A_F^T + gamma^-1 I (Woodbury). In float that loses
 * gamma * round-off (6e-2) wherever the free columns do not span the DOF directions or depend on
 * each other, so here the Gram matrix A_F A_F^T (updated by rank-one changes as W changes) gets a
 * semidefinite Cholesky factorisation A_F A_F^T = L L^T in which an axis whose pivot is round-off
 * (below dodeca_wls_rank_tolerance times its diagonal entry, the part of the axis the previous ones
 * do not explain, or below the axis' dodeca_wls_gram_floor; and every axis once as many as there
 * are free inputs are kept) is dropped: its column of L is
 * zero and its 1 / L_kk is taken as 0 (the free rotors' geometry lacks that direction, whose exact
 * contribution is 0). With R the axes kept, A_F = L_R Q^T with Q = A_F,R^T L_RR^-T orthonormal, and
 *   delta = Q v,  (L^T L + gamma^-1 I) v = L^T r,  i.e. delta_i = a_i . y,  y = L_RR^-T v (0 off R),
 * DOF x DOF algebra written out below for this vehicle's DOF. At a stationary point up to
 * DODECA_WLS_REFINEMENTS steps of iterative refinement against A_F itself restore the accuracy that
 * forming L^T L squares away (each step shrinks the error by about round-off x cond(L^T L + gamma^-1 I),
 * at most 6e-8 x 1e6 in float). The
 * bound multipliers come from the gradient -a_i . z + u_i - u^h_i with z = gamma (r - A_F delta)
 * (the residual A u - tv is -z / gamma). */

static @R dodeca_wls_bound(int side) { return side < 0 ? dodeca_u_min : dodeca_u_max; }

/* The factorisation of one subproblem. */
typedef struct {
  @R L[DODECA_DOF][DODECA_DOF]; /* A_F A_F^T = L L^T, lower; dropped axes: zero columns */
  @R L_inv[DODECA_DOF];         /* 1 / diag(L), 0 on dropped axes */
  @R S[DODECA_DOF][DODECA_DOF]; /* L^T L + gamma^-1 I = S S^T, lower */
  @R S_inv[DODECA_DOF];         /* 1 / diag(S) */
} dodeca_wls_factors;

@WLS_BASIC
/* Column k of L from the data, for an axis whose Gram pivot is too small to trust: the part e of
 * row k of A_F that the kept axes before it do not explain, by classical Gram-Schmidt twice over
 * the free inputs (e = row_k - sum_j c_j row_j, c from L and then corrected once from e itself),
 * so that |e| comes out to round-off of the data, not of the Gram matrix. The axis is kept
 * (L_kk = |e|, L_ik = row_i . e / |e| below) if |e| exceeds the round-off of the combination,
 * else dropped (its column zero). Returns 1 if kept. */
static int dodeca_wls_orthogonalise(const signed char ws[DODECA_N_ROTORS], @R gram[DODECA_DOF][DODECA_DOF], int k,
                                    dodeca_wls_factors* f) {
  @R c[DODECA_DOF], t[DODECA_DOF], q[DODECA_DOF], e2 = 0.0@F, r2 = 0.0@F, b;
  int i, j, pass;
  dodeca_wls_zero(c);
  dodeca_wls_zero(t);
  for (j = k - 1; j >= 0; --j) { /* c = L_RR^-T (row k of L) on the kept axes before k */
    @R v = f->L[k][j];
    for (i = j + 1; i < k; ++i) v -= f->L[i][j] * c[i];
    c[j] = v * f->L_inv[j];
  }
  for (pass = 0; pass < 2; ++pass) {
    @R g[DODECA_DOF]; /* e_r = a_r . g over the free inputs: g = (-c, 1, 0...) */
    for (j = 0; j < DODECA_DOF; ++j) {
      g[j] = j < k ? -c[j] : (j == k ? 1.0@F : 0.0@F);
      q[j] = 0.0@F;
    }
    e2 = 0.0@F;
    r2 = 0.0@F;
    for (i = 0; i < DODECA_N_ROTORS; ++i) {
      const @R* a = dodeca_wls_A[i];
      @R e;
      if (ws[i] != 0) continue;
      e = dodeca_wls_dot(a, g);
      e2 += e * e;
      r2 += a[k] * a[k];
      dodeca_wls_axpy(q, a, e); /* q_j = row_j . e */
    }
    if (pass == 1) break;
    for (j = 0; j < k; ++j) { /* the part of e the kept axes explain: c += G^-1 q, G = L_RR L_RR^T */
      @R v = q[j];
      for (i = 0; i < j; ++i) v -= f->L[j][i] * t[i];
      t[j] = v * f->L_inv[j];
    }
    for (j = k - 1; j >= 0; --j) {
      @R v = t[j];
      for (i = j + 1; i < k; ++i) v -= f->L[i][j] * t[i];
      t[j] = v * f->L_inv[j];
      c[j] += t[j];
    }
  }
  /* e is a combination of the rows of size b = |row_k| + sum_j |c_j| |row_j|, so round-off leaves
   * about epsilon b in it: below dodeca_wls_rank_tolerance b the axis is taken as lacking. */
  b = @SQRT(r2);
  for (j = 0; j < k; ++j) b += @FABS(c[j]) * @SQRT(gram[j][j]);
  b *= dodeca_wls_rank_tolerance;
  if (e2 > b * b && e2 > 0.0@F) {
    f->L[k][k] = @SQRT(e2);
    f->L_inv[k] = 1.0@F / f->L[k][k];
    for (i = k + 1; i < DODECA_DOF; ++i) f->L[i][k] = q[i] * f->L_inv[k];
    return 1;
  }
  f->L[k][k] = 0.0@F;
  f->L_inv[k] = 0.0@F;
  for (i = k + 1; i < DODECA_DOF; ++i) f->L[i][k] = 0.0@F;
  return 0;
}

@WLS_ALGEBRA
/* The Gram matrix A_F A_F^T (lower triangle) and d from the working set; returns the number of
 * free inputs. */
static int dodeca_wls_rebuild(const signed char ws[DODECA_N_ROTORS], @R gram[DODECA_DOF][DODECA_DOF],
                              @R d[DODECA_DOF]) {
  int i, free_count = 0;
  dodeca_wls_zero(d);
  dodeca_wls_zero_gram(gram);
  for (i = 0; i < DODECA_N_ROTORS; ++i) {
    if (ws[i] == 0) {
      dodeca_wls_rank1(gram, dodeca_wls_A[i], 1);
      ++free_count;
    } else {
      dodeca_wls_axpy(d, dodeca_wls_A[i], dodeca_wls_bound(ws[i]) - dodeca_u_hover[i]);
    }
  }
  return free_count;
}

/* Moves input i to the bound `side` (-1 u_min, +1 u_max) or frees it (0), updating the Gram matrix,
 * d and the number of free inputs. */
static void dodeca_wls_move(int i, int side, signed char ws[DODECA_N_ROTORS], @R gram[DODECA_DOF][DODECA_DOF],
                            @R d[DODECA_DOF], int* free_count) {
  const @R* a = dodeca_wls_A[i];
  const int old = ws[i];
  if (old == side) return;
  if (old == 0) {
    dodeca_wls_rank1(gram, a, 0);
    --*free_count;
  } else {
    dodeca_wls_axpy(d, a, dodeca_u_hover[i] - dodeca_wls_bound(old));
  }
  if (side == 0) {
    dodeca_wls_rank1(gram, a, 1);
    ++*free_count;
  } else {
    dodeca_wls_axpy(d, a, dodeca_wls_bound(side) - dodeca_u_hover[i]);
  }
  ws[i] = (signed char)side;
}

/* The subproblem's minimiser: ubar on the free inputs, w = A_F delta. */
static void dodeca_wls_minimiser(const signed char ws[DODECA_N_ROTORS], const dodeca_wls_factors* f,
                                 const @R r[DODECA_DOF], @R ubar[DODECA_N_ROTORS], @R w[DODECA_DOF]) {
  @R c[DODECA_DOF], y[DODECA_DOF];
  int i;
  dodeca_wls_lt(f, r, c);
  dodeca_wls_zero(w);
  dodeca_wls_apply(f, c, y, w);
  for (i = 0; i < DODECA_N_ROTORS; ++i)
    if (ws[i] == 0) ubar[i] = dodeca_u_hover[i] + dodeca_wls_dot(dodeca_wls_A[i], y);
}

/* One step of iterative refinement of ubar against A_F (the Gram matrix squares the condition
 * number; the residual does not), then z = gamma (r - A_F delta). Returns the largest change of
 * ubar. */
static @R dodeca_wls_refine(const signed char ws[DODECA_N_ROTORS], const dodeca_wls_factors* f,
                              const @R r[DODECA_DOF], @R ubar[DODECA_N_ROTORS], @R z[DODECA_DOF]) {
  @R q[DODECA_DOF], c[DODECA_DOF], y[DODECA_DOF], change = 0.0@F;
  int a, i;
  for (a = 0; a < DODECA_DOF; ++a) z[a] = r[a];
  for (i = 0; i < DODECA_N_ROTORS; ++i)
    if (ws[i] == 0) dodeca_wls_axpy(z, dodeca_wls_A[i], dodeca_u_hover[i] - ubar[i]); /* r - A_F delta */
  dodeca_wls_zero(q);
  for (i = 0; i < DODECA_N_ROTORS; ++i)
    if (ws[i] == 0) { /* the gradient residual A_F^T (r - A_F delta) - gamma^-1 delta, mapped by A_F */
      const @R* ai = dodeca_wls_A[i];
      dodeca_wls_axpy(q, ai, dodeca_wls_dot(ai, z) - dodeca_wls_inv_gamma * (ubar[i] - dodeca_u_hover[i]));
    }
  dodeca_wls_lsolve(f, q, c); /* Q^T of it: L_RR^-1 on the kept axes */
  dodeca_wls_zero(q);
  dodeca_wls_apply(f, c, y, q); /* q = A_F (the correction of delta) */
  for (i = 0; i < DODECA_N_ROTORS; ++i)
    if (ws[i] == 0) {
      const @R step = dodeca_wls_dot(dodeca_wls_A[i], y);
      ubar[i] += step;
      if (@FABS(step) > change) change = @FABS(step);
    }
  for (a = 0; a < DODECA_DOF; ++a) z[a] = dodeca_wls_gamma * (z[a] - q[a]);
  return change;
}

/* The largest step from u towards ubar inside the box: alpha, and the free input that stops it
 * (-1: none, alpha = 1). */
static int dodeca_wls_step(const signed char ws[DODECA_N_ROTORS], const @R u[DODECA_N_ROTORS],
                           const @R ubar[DODECA_N_ROTORS], @R* alpha) {
  int i, block = -1;
  *alpha = 1.0@F;
  for (i = 0; i < DODECA_N_ROTORS; ++i) {
    @R p;
    if (ws[i] != 0) continue;
    p = ubar[i] - u[i];
    if (p > 0.0@F && ubar[i] > dodeca_u_max) {
      const @R a = (dodeca_u_max - u[i]) / p;
      if (a < *alpha) {
        *alpha = a;
        block = i;
      }
    } else if (p < 0.0@F && ubar[i] < dodeca_u_min) {
      const @R a = (dodeca_u_min - u[i]) / p;
      if (a < *alpha) {
        *alpha = a;
        block = i;
      }
    }
  }
  return block;
}

void dodeca_wls_init(dodeca_wls_state* s) {
  int i;
  for (i = 0; i < DODECA_N_ROTORS; ++i) {
    s->working_set[i] = 0;
    s->u[i] = dodeca_u_hover[i];
  }
}

int dodeca_allocate_wls(const @R t[6], @R u[DODECA_N_ROTORS], dodeca_wls_state* s) {
  @R tw[6], tv[DODECA_DOF], gram[DODECA_DOF][DODECA_DOF], d[DODECA_DOF], r[DODECA_DOF], z[DODECA_DOF];
  @R w[DODECA_DOF], ubar[DODECA_N_ROTORS];
  dodeca_wls_factors f;
  signed char* ws = s->working_set; /* within a call, -2 / +2: held at its bound for the rest of it */
  int i, j, k, it, free_count, freed = -1, converged = 0, factored = 1;
  for (k = 0; k < 6; ++k) {
    if (!(@FABS(t[k]) <= @MAX)) { /* NaN or infinite: hover */
      for (i = 0; i < DODECA_N_ROTORS; ++i) u[i] = dodeca_u_hover[i];
      return DODECA_WLS_NOT_FINITE;
    }
    tw[k] = dodeca_wls_axis_weights[k] * dodeca_wls_inv_sigma * t[k];
  }
  for (j = 0; j < DODECA_DOF; ++j) {
    @R v = 0.0@F;
    for (k = 0; k < 6; ++k) v += dodeca_wls_K[j][k] * tw[k];
    tv[j] = v;
  }
  free_count = dodeca_wls_rebuild(ws, gram, d);
  for (i = 0; i < DODECA_N_ROTORS; ++i) u[i] = s->u[i]; /* feasible, consistent with ws (warm start) */
  for (it = 0; it < DODECA_WLS_MAX_ITERATIONS; ++it) {
    @R alpha, worst_val = 0.0@F;
    int block, worst = -1;
    for (j = 0; j < DODECA_DOF; ++j) r[j] = tv[j] - dodeca_wls_Ah[j] - d[j];
    if (!dodeca_wls_factor(ws, gram, free_count, &f)) {
      factored = 0;
      break;
    }
    dodeca_wls_minimiser(ws, &f, r, ubar, w);
    block = dodeca_wls_step(ws, u, ubar, &alpha);
    if (block < 0) { /* a candidate solution: refine it, then check it again */
      for (k = 0; k < DODECA_WLS_REFINEMENTS; ++k)
        if (!(dodeca_wls_refine(ws, &f, r, ubar, z) > dodeca_wls_refine_tolerance)) break;
      block = dodeca_wls_step(ws, u, ubar, &alpha);
    }
    if (block >= 0) {
      const int side = ubar[block] > dodeca_u_max ? 1 : -1;
      for (i = 0; i < DODECA_N_ROTORS; ++i)
        if (ws[i] == 0) u[i] += alpha * (ubar[i] - u[i]);
      u[block] = dodeca_wls_bound(side);
      dodeca_wls_move(block, side, ws, gram, d, &free_count);
      /* The input just freed wants back at once, without a step: its multiplier was below zero by
       * round-off only (a tie at this precision). It stays at its bound for the rest of the call,
       * else the method would cycle. */
      if (block == freed && alpha == 0.0@F) ws[block] = (signed char)(2 * side);
      freed = -1;
      continue;
    }
    /* Stationary on the working set: the most negative bound multiplier leaves it. */
    for (i = 0; i < DODECA_N_ROTORS; ++i) {
      @R az, g, lambda, tol;
      if (ws[i] == 0) {
        u[i] = ubar[i];
        continue;
      }
      if (ws[i] == 2 || ws[i] == -2) continue; /* pinned */
      az = dodeca_wls_dot(dodeca_wls_A[i], z);
      g = -az + u[i] - dodeca_u_hover[i];
      lambda = ws[i] < 0 ? g : -g; /* >= 0 at a KKT point */
      tol = dodeca_wls_dual_tolerance * (1.0@F + @FABS(az) + @FABS(u[i] - dodeca_u_hover[i]));
      if (lambda < -tol && lambda < worst_val) {
        worst_val = lambda;
        worst = i;
      }
    }
    if (worst < 0) {
      converged = 1;
      ++it;
      break;
    }
    dodeca_wls_move(worst, 0, ws, gram, d, &free_count);
    freed = worst;
  }
  if (!factored) { /* cannot happen for finite data (the matrix is >= gamma^-1 I): start afresh */
    dodeca_wls_init(s);
    dodeca_allocate_matrix(t, u);
    return DODECA_WLS_NOT_FACTORED;
  }
  for (i = 0; i < DODECA_N_ROTORS; ++i) {
    s->u[i] = u[i]; /* the next call continues from here */
    if (ws[i] == 2 || ws[i] == -2) ws[i] = (signed char)(ws[i] / 2);
  }
  if (!converged) {
    dodeca_allocate_matrix(t, u);
    return DODECA_WLS_ITERATION_LIMIT;
  }
  return it;
}
)";

/// "x[i][j]" and friends for the emitted straight-line code.
std::string at(const char* m, int i, int j) { return std::string(m) + "[" + std::to_string(i) + "][" + std::to_string(j) + "]"; }
std::string at(const char* v, int i) { return std::string(v) + "[" + std::to_string(i) + "]"; }

/// The WLS helpers written out for the vehicle's DOF (no loops and no index arithmetic: the
/// compiler keeps the DOF-vectors in registers): a · z, gram ± a aᵀ, d += e a, the factorisation
/// of a subproblem (semidefinite Cholesky of the Gram matrix, then of Lᵀ L + γ⁻¹ I) and its
/// triangular solves. f->L and f->S are lower triangular; 1 / L_kk = 0 marks a dropped axis, which
/// makes every solve below skip it without a branch.
std::string wls_helpers(int D) {
  std::ostringstream s;
  s << "/* a . z */\nstatic @R dodeca_wls_dot(const @R a[DODECA_DOF], const @R z[DODECA_DOF]) {\n  return ";
  for (int j = 0; j < D; ++j) s << (j ? " + " : "") << at("a", j) << " * " << at("z", j);
  s << ";\n}\n\n/* gram += a a^T (add) or gram -= a a^T, lower triangle */\n"
    << "static void dodeca_wls_rank1(@R gram[DODECA_DOF][DODECA_DOF], const @R a[DODECA_DOF], int add) {\n"
    << "  if (add) {\n";
  for (int sign = 0; sign < 2; ++sign) {
    for (int j = 0; j < D; ++j)
      for (int k = 0; k <= j; ++k)
        s << "    " << at("gram", j, k) << (sign ? " -= " : " += ") << at("a", j) << " * " << at("a", k) << ";\n";
    s << (sign ? "  }\n}\n\n" : "  } else {\n");
  }
  // Zeroing written out too: a compiler turns a zeroing loop into a call of memset.
  s << "/* v = 0 */\nstatic void dodeca_wls_zero(@R v[DODECA_DOF]) {\n";
  for (int j = 0; j < D; ++j) s << "  " << at("v", j) << " = 0.0@F;\n";
  s << "}\n\n/* gram = 0 (lower triangle) */\nstatic void dodeca_wls_zero_gram(@R gram[DODECA_DOF][DODECA_DOF]) {\n";
  for (int j = 0; j < D; ++j)
    for (int k = 0; k <= j; ++k) s << "  " << at("gram", j, k) << " = 0.0@F;\n";
  s << "}\n\n";
  s << "/* d += e a */\nstatic void dodeca_wls_axpy(@R d[DODECA_DOF], const @R a[DODECA_DOF], @R e) {\n";
  for (int j = 0; j < D; ++j) s << "  " << at("d", j) << " += e * " << at("a", j) << ";\n";
  s << "}\n\n";
  return s.str();
}

/// The factorisation of a subproblem and its triangular solves, written out for the DOF.
std::string wls_algebra(int D) {
  std::ostringstream s;
  // The factorisation.
  s << "/* gram = L L^T, then L^T L + gamma^-1 I = S S^T. An axis whose pivot the Gram matrix cannot be\n"
    << " * trusted with (below dodeca_wls_gram_trust of its diagonal, or below its round-off floor) gets its\n"
    << " * column from the data instead (dodeca_wls_orthogonalise: kept or dropped); every axis after the\n"
    << " * free_count-th kept is dropped (the free columns span no more). 0 if S is not positive definite\n"
    << " * (it is >= gamma^-1 I). */\n"
    << "static int dodeca_wls_factor(const signed char ws[DODECA_N_ROTORS], @R gram[DODECA_DOF][DODECA_DOF],\n"
    << "                             int free_count, dodeca_wls_factors* f) {\n"
    << "  @R p;\n  int kept = 0;\n";
  for (int k = 0; k < D; ++k) {
    s << "  p = " << at("gram", k, k);
    for (int j = 0; j < k; ++j) s << " - " << at("f->L", k, j) << " * " << at("f->L", k, j);
    s << ";\n  if (kept < free_count && p > dodeca_wls_gram_trust * " << at("gram", k, k) << " && p > "
      << at("dodeca_wls_gram_floor", k) << ") {\n    ++kept;\n    " << at("f->L", k, k) << " = @SQRT(p);\n    "
      << at("f->L_inv", k) << " = 1.0@F / " << at("f->L", k, k) << ";\n";
    for (int i = k + 1; i < D; ++i) {
      s << "    " << at("f->L", i, k) << " = (" << at("gram", i, k);
      for (int j = 0; j < k; ++j) s << " - " << at("f->L", i, j) << " * " << at("f->L", k, j);
      s << ") * " << at("f->L_inv", k) << ";\n";
    }
    s << "  } else if (kept < free_count && dodeca_wls_orthogonalise(ws, gram, " << k << ", f)) {\n    ++kept;\n  } else {\n    "
      << at("f->L", k, k) << " = 0.0@F;\n    " << at("f->L_inv", k) << " = 0.0@F;\n";
    for (int i = k + 1; i < D; ++i) s << "    " << at("f->L", i, k) << " = 0.0@F;\n";
    s << "  }\n";
  }
  for (int a = 0; a < D; ++a)
    for (int b = 0; b <= a; ++b) {
      s << "  " << at("f->S", a, b) << " = " << (a == b ? "dodeca_wls_inv_gamma" : "0.0@F");
      for (int i = a; i < D; ++i) s << " + " << at("f->L", i, a) << " * " << at("f->L", i, b);
      s << ";\n";
    }
  for (int k = 0; k < D; ++k) {
    s << "  p = " << at("f->S", k, k);
    for (int j = 0; j < k; ++j) s << " - " << at("f->S", k, j) << " * " << at("f->S", k, j);
    s << ";\n  if (!(p > 0.0@F)) return 0;\n  " << at("f->S", k, k) << " = @SQRT(p);\n  " << at("f->S_inv", k)
      << " = 1.0@F / " << at("f->S", k, k) << ";\n";
    for (int i = k + 1; i < D; ++i) {
      s << "  " << at("f->S", i, k) << " = (" << at("f->S", i, k);
      for (int j = 0; j < k; ++j) s << " - " << at("f->S", i, j) << " * " << at("f->S", k, j);
      s << ") * " << at("f->S_inv", k) << ";\n";
    }
  }
  s << "  return 1;\n}\n\n";

  s << "/* c = L^T r */\nstatic void dodeca_wls_lt(const dodeca_wls_factors* f, const @R r[DODECA_DOF], @R c[DODECA_DOF]) {\n";
  for (int a = 0; a < D; ++a) {
    s << "  " << at("c", a) << " = ";
    for (int i = a; i < D; ++i) s << (i > a ? " + " : "") << at("f->L", i, a) << " * " << at("r", i);
    s << ";\n";
  }
  s << "}\n\n/* c = L_RR^-1 q on the kept axes, 0 on the dropped ones */\n"
    << "static void dodeca_wls_lsolve(const dodeca_wls_factors* f, const @R q[DODECA_DOF], @R c[DODECA_DOF]) {\n";
  for (int j = 0; j < D; ++j) {
    s << "  " << at("c", j) << " = (" << at("q", j);
    for (int k = 0; k < j; ++k) s << " - " << at("f->L", j, k) << " * " << at("c", k);
    s << ") * " << at("f->L_inv", j) << ";\n";
  }
  s << "}\n\n/* v = (S S^T)^-1 c, y = L_RR^-T v (0 on the dropped axes) and, if w is given, w += L v */\n"
    << "static void dodeca_wls_apply(const dodeca_wls_factors* f, const @R c[DODECA_DOF], @R y[DODECA_DOF], @R* w) {\n"
    << "  @R x[DODECA_DOF], v[DODECA_DOF];\n";
  for (int j = 0; j < D; ++j) {
    s << "  " << at("x", j) << " = (" << at("c", j);
    for (int k = 0; k < j; ++k) s << " - " << at("f->S", j, k) << " * " << at("x", k);
    s << ") * " << at("f->S_inv", j) << ";\n";
  }
  for (int j = D - 1; j >= 0; --j) {
    s << "  " << at("v", j) << " = (" << at("x", j);
    for (int k = j + 1; k < D; ++k) s << " - " << at("f->S", k, j) << " * " << at("v", k);
    s << ") * " << at("f->S_inv", j) << ";\n";
  }
  for (int j = D - 1; j >= 0; --j) {
    s << "  " << at("y", j) << " = (" << at("v", j);
    for (int i = j + 1; i < D; ++i) s << " - " << at("f->L", i, j) << " * " << at("y", i);
    s << ") * " << at("f->L_inv", j) << ";\n";
  }
  s << "  if (w) {\n";
  for (int i = 0; i < D; ++i) {
    s << "    " << at("w", i) << " += ";
    for (int a = 0; a <= i; ++a) s << (a ? " + " : "") << at("f->L", i, a) << " * " << at("v", a);
    s << ";\n";
  }
  s << "  }\n}\n\n";
  return s.str();
}

}  // namespace

std::string fnv1a64_hex(const std::string& text) {
  constexpr std::uint64_t kOffset = 14695981039346656037ULL;
  constexpr std::uint64_t kPrime = 1099511628211ULL;
  std::uint64_t h = kOffset;
  for (unsigned char ch : text) {
    h ^= ch;
    h *= kPrime;
  }
  char buf[32];
  std::snprintf(buf, sizeof buf, "fnv1a64:%016llx", static_cast<unsigned long long>(h));
  return buf;
}

namespace {

/// The configuration's limits and the options, checked before anything is written.
void check_inputs(const Configuration& c, const AllocationMatrix& C_in, const VectorX& u_h, const CAllocatorOptions& o) {
  const int n = c.size();
  if (n > kCAllocatorMaxRotors)
    throw InputError("--format c: the configuration has " + std::to_string(n) +
                     " rotors; the generated allocator supports at most " + std::to_string(kCAllocatorMaxRotors));
  if (C_in.rows() != n || C_in.cols() != 6)
    throw InputError("allocation matrix: expected " + std::to_string(n) + " x 6, got " + std::to_string(C_in.rows()) +
                     " x " + std::to_string(C_in.cols()));
  if (!C_in.allFinite()) throw InputError("allocation matrix: contains a non-finite entry");
  if (u_h.size() != n)
    throw InputError("hover input: expected " + std::to_string(n) + " entries, got " + std::to_string(u_h.size()));
  if (!u_h.allFinite()) throw InputError("hover input: contains a non-finite entry");
  if (!(o.wls.gamma > 0.0)) throw InputError("wls.gamma: must be > 0");
  if (o.wls.max_iterations < 1) throw InputError("wls.max_iterations: must be >= 1");
  if (!(o.wls.dual_tolerance >= 0.0)) throw InputError("wls.dual_tolerance: must be >= 0");
  if (!o.wls.axis_weights.allFinite() || !(o.wls.axis_weights.minCoeff() > 0.0))
    throw InputError("wls.axis_weights: must be finite and > 0");
}

/// What the two files are written from.
struct CAllocatorData {
  const Configuration& c;
  const CAllocatorOptions& o;
  const Precision& p;
  std::string name, hash, R;
  int n = 0, dof = 0;
  const ModuleParams& mp;
  ActuationMatrix M;
  Wrench t_h;
  AllocationMatrix C;
  VectorX u_h;
  double sigma = 0.0;
  MatrixX K, A;
  VectorX Ah;
  double dual_tol = 0.0;
};

/// dodeca_allocator.h: the interface, the units and frames, the iteration bound.
std::string header_text(const CAllocatorData& d) {
  const CAllocatorOptions& o = d.o;
  const Precision& p = d.p;
  const ModuleParams& mp = d.mp;
  const std::string& name = d.name;
  const std::string& R = d.R;
  const int n = d.n, dof = d.dof;
  const MatrixX& K = d.K;
  std::ostringstream h;
  h << "/* dodeca_allocator.h: the control allocator of the Dodecacopter configuration '" << name << "'\n"
    << " * generated by `dodeca export --format c` (docs/exports.md, \"On the flight controller\").\n"
    << " *\n"
    << " * configuration: '" << name << "', " << n << " modules, " << dof << "DOF, JSON " << d.hash << "\n"
    << " *   (FNV-1a of the configuration file dodeca writes for it: dodeca::config_file_text)\n"
    << " * allocation matrix C: " << comment_text(o.allocation_name) << "; precision: " << R << "\n"
    << " *\n"
    << " * Units and frames: dodeca's body frame, x forward, y left, z up (FLU), origin at the centre of mass.\n"
    << " *   t = [f_x f_y f_z tau_x tau_y tau_z]: the total wrench demanded of the rotors, N and N m, hover\n"
    << " *   included (t = t^h holds the vehicle at hover; dodeca_hover() gives t^h and u^h). PX4 and\n"
    << " *   ArduPilot use FRD: t = diag(1, -1, -1, 1, -1, -1) t_FRD, dodeca_wrench_from_frd().\n"
    << " *   u_i: input of module i (normalised squared rotor speed) in [u_min, u_max] = [" << lit(mp.u_min, kDouble)
    << ", " << lit(mp.u_max, kDouble) << "];\n"
    << " *   rotor i is module i of the configuration, the order of every dodeca export.\n";
  if (dof < 6)
    h << " *   " << dof << "DOF: t keeps its 6 entries; the components outside the range of M_tt"
      << (K.cwiseAbs().col(0).sum() + K.cwiseAbs().col(1).sum() == 0.0 ? " (f_x and f_y)" : "") << " are ignored.\n";
  h << " *\n"
    << " * dodeca_allocate_wls: box-constrained weighted least squares, gamma = " << lit(o.wls.gamma, kDouble)
    << ", by an active-set method\n"
    << " *   warm-started from the caller's state. Worst-case iteration bound: DODECA_WLS_MAX_ITERATIONS = "
    << o.wls.max_iterations << "\n"
    << " *   (the library's WlsOptions::max_iterations; each iteration adds or frees one bound, O(" << dof
    << " n) work plus a " << dof << " x " << dof << "\n"
    << " *   Cholesky factorisation). At the bound it returns DODECA_WLS_ITERATION_LIMIT and u is the matrix\n"
    << " *   method's answer; the state keeps the iterate, so the next call goes on from there.\n"
    << " * No heap, no global state written, nothing called but <math.h>'s " << p.sqrt << " and " << p.fabs << ".\n"
    << " */\n"
    << "#ifndef DODECA_ALLOCATOR_H\n#define DODECA_ALLOCATOR_H\n\n"
    << "#define DODECA_N_ROTORS " << n << "\n"
    << "/* Degrees of freedom: rank of M_tt, the dimension the WLS works in. */\n"
    << "#define DODECA_DOF " << dof << "\n"
    << "#define DODECA_REAL " << R << "\n"
    << "#ifndef DODECA_WLS_MAX_ITERATIONS\n#define DODECA_WLS_MAX_ITERATIONS " << o.wls.max_iterations
    << "\n#endif\n"
    << "/* Steps of iterative refinement of each candidate solution, at most (fewer once a step changes no\n"
    << " * input by more than dodeca_wls_refine_tolerance). */\n"
    << "#define DODECA_WLS_REFINEMENTS " << (o.double_precision ? kCAllocatorDoubleRefinements : kCAllocatorFloatRefinements)
    << "\n\n"
    << "/* Negative results of dodeca_allocate_wls. */\n"
    << "#define DODECA_WLS_NOT_FINITE (-1)      /* t has a NaN or infinite entry: u = u^h */\n"
    << "#define DODECA_WLS_ITERATION_LIMIT (-2) /* not converged in DODECA_WLS_MAX_ITERATIONS: u = matrix method */\n"
    << "#define DODECA_WLS_NOT_FACTORED (-3)    /* the Gram matrix lost definiteness: u = matrix method, state reset */\n\n"
    << "/* The WLS state, owned by the caller: the working set and the last solution. */\n"
    << "typedef struct dodeca_wls_state {\n"
    << "  signed char working_set[DODECA_N_ROTORS]; /* -1 at u_min, +1 at u_max, 0 free */\n"
    << "  " << R << " u[DODECA_N_ROTORS];\n"
    << "} dodeca_wls_state;\n\n"
    << "#ifdef __cplusplus\nextern \"C\" {\n#endif\n\n"
    << "/* Cold start: no bound held, the last solution u^h. */\n"
    << "void dodeca_wls_init(dodeca_wls_state* s);\n"
    << "/* u for the wrench t (N, N m, FLU, hover included). Returns the active-set iterations used (>= 1),\n"
    << " * or a negative DODECA_WLS_* code, u then as that code says. */\n"
    << "int dodeca_allocate_wls(const " << R << " t[6], " << R << " u[DODECA_N_ROTORS], dodeca_wls_state* s);\n"
    << "/* The matrix method: u = u^h + C (t - t^h) with thrust-priority scaling, clipped to the box. */\n"
    << "void dodeca_allocate_matrix(const " << R << " t[6], " << R << " u[DODECA_N_ROTORS]);\n"
    << "/* The hover input u^h and hover wrench t^h (M_tt u^h = t^h). */\n"
    << "void dodeca_hover(" << R << " u_h[DODECA_N_ROTORS], " << R << " t_h[6]);\n"
    << "/* The wrench t = M_tt u the inputs u produce (N, N m, FLU). */\n"
    << "void dodeca_wrench(const " << R << " u[DODECA_N_ROTORS], " << R << " t[6]);\n"
    << "/* A wrench from FRD to dodeca's FLU body frame (its own inverse: FLU to FRD as well). */\n"
    << "void dodeca_wrench_from_frd(const " << R << " t_frd[6], " << R << " t[6]);\n\n"
    << "#ifdef __cplusplus\n}\n#endif\n\n#endif /* DODECA_ALLOCATOR_H */\n";
  return h.str();
}

/// dodeca_allocator.c: the data as static const arrays and the specialised code.
std::string source_text(const CAllocatorData& d) {
  const CAllocatorOptions& o = d.o;
  const Precision& p = d.p;
  const ModuleParams& mp = d.mp;
  const std::string& name = d.name;
  const std::string& R = d.R;
  const int dof = d.dof;
  const ActuationMatrix& M = d.M;
  const Wrench& t_h = d.t_h;
  const AllocationMatrix& C = d.C;
  const VectorX& u_h = d.u_h;
  const double sigma = d.sigma, dual_tol = d.dual_tol;
  const MatrixX& K = d.K;
  const MatrixX& A = d.A;
  const VectorX& Ah = d.Ah;
  const auto decl = [&](const std::string& name_dims, const std::string& init) {
    return "static const " + R + " " + name_dims + " = " + init + ";\n";
  };
  std::ostringstream s;
  s << "/* dodeca_allocator.c: the control allocator of the Dodecacopter configuration '" << name << "'\n"
    << " * (" << d.hash << "), generated by `dodeca export --format c`; dodeca_allocator.h says how to call it. */\n"
    << "#include \"dodeca_allocator.h\"\n\n#include <math.h>\n\n"
    << "/* Actuation matrix M_tt (Fact II.6, Definition III.1): t = M_tt u; rows f_x f_y f_z tau_x tau_y tau_z. */\n"
    << decl("dodeca_M_tt[6][DODECA_N_ROTORS]", rows(M, p))
    << "/* Allocation matrix C (" << comment_text(o.allocation_name) << "), one row per rotor: u = u^h + C (t - t^h). */\n"
    << decl("dodeca_C[DODECA_N_ROTORS][6]", rows(C, p))
    << "/* Hover input u^h and hover wrench t^h (eq. 10): M_tt u^h = t^h. */\n"
    << decl("dodeca_u_hover[DODECA_N_ROTORS]", list(u_h, p, ""))
    << decl("dodeca_t_hover[6]", list(t_h, p, ""))
    << "/* The input box [u_min, u_max] (eq. 1). */\n"
    << decl("dodeca_u_min", lit(mp.u_min, p)) << decl("dodeca_u_max", lit(mp.u_max, p))
    << "/* WLS weights: axis weights W_v, gamma, 1 / gamma, 1 / sigma_max(M_tt), the multiplier tolerance. */\n"
    << decl("dodeca_wls_axis_weights[6]", list(o.wls.axis_weights, p, ""))
    << decl("dodeca_wls_gamma", lit(o.wls.gamma, p)) << decl("dodeca_wls_inv_gamma", lit(1.0 / o.wls.gamma, p))
    << decl("dodeca_wls_inv_sigma", lit(1.0 / sigma, p))
    << decl("dodeca_wls_dual_tolerance", lit(dual_tol, p))
    << "/* Gram pivots above this fraction of their diagonal entry are trusted; an axis whose part the\n"
    << " * other axes do not explain, computed from the data, is within dodeca_wls_rank_tolerance of the\n"
    << " * size of the combination is dropped (a direction the free rotors lack). */\n"
    << decl("dodeca_wls_gram_trust", lit(o.double_precision ? kCAllocatorDoubleGramTrust : kCAllocatorFloatGramTrust, p))
    << decl("dodeca_wls_rank_tolerance", lit(o.double_precision ? kCAllocatorDoubleRankTolerance
                                                                 : kCAllocatorFloatRankTolerance, p))
    << "/* Refinement of a candidate solution stops once a step changes no input by more than this. */\n"
    << decl("dodeca_wls_refine_tolerance", lit((mp.u_max - mp.u_min) * (o.double_precision ? kCAllocatorDoubleRefineTolerance
                                                                                       : kCAllocatorFloatRefineTolerance), p))
    << "/* The round-off the Gram matrix of the free columns gathers on an axis as inputs come and go within\n"
    << " * a call (it is rebuilt at every call): a pivot below it is taken as zero. */\n"
    << decl("dodeca_wls_gram_floor[DODECA_DOF]", list(VectorX((A.array().square().rowwise().sum() *
                                                             (o.double_precision ? kCAllocatorDoubleGramFloor
                                                                                 : kCAllocatorFloatGramFloor)).matrix()),
                                                      p, ""))
    << "/* WLS in the range of W_v M_tt: orthonormal basis K (rows), A = K^T W_v M_tt / sigma_max (one row per\n"
    << " * rotor: a_i), A u^h. */\n"
    << decl("dodeca_wls_K[DODECA_DOF][6]", rows(K, p))
    << decl("dodeca_wls_A[DODECA_N_ROTORS][DODECA_DOF]", rows(A.transpose(), p))
    << decl("dodeca_wls_Ah[DODECA_DOF]", list(Ah, p, ""));
  std::string code = kCode;
  code.replace(code.find("@WLS_BASIC\n"), std::string("@WLS_BASIC\n").size(), wls_helpers(dof));
  code.replace(code.find("@WLS_ALGEBRA\n"), std::string("@WLS_ALGEBRA\n").size(), wls_algebra(dof));
  s << specialise(code, p);
  return s.str();
}

}  // namespace

CAllocatorFiles c_allocator(const Configuration& c, const AllocationMatrix& C_in, const VectorX& u_h,
                            const CAllocatorOptions& o) {
  check_inputs(c, C_in, u_h, o);
  const int n = c.size();
  const Precision& p = o.double_precision ? kDouble : kFloat;
  const ModuleParams& mp = c.params();
  const ActuationMatrix M = actuation_matrix(c);
  const Wrench t_h = hover_wrench(c);
  const int dof = degrees_of_freedom(M);
  // C as sim::MatrixAllocator uses it: rows of rotors the allocation does not use are exact zeros.
  AllocationMatrix C = C_in;
  const double row_max = C.rowwise().norm().maxCoeff();
  for (Eigen::Index i = 0; i < C.rows(); ++i)
    if (C.row(i).norm() <= tol::kRankRelative * row_max) C.row(i).setZero();
  // The WLS data (allocation::WlsAllocator): σ_max, W_v M / σ_max in the basis K of its range.
  const double sigma = Eigen::JacobiSVD<MatrixX>(M).singularValues()(0);
  const MatrixX WM = o.wls.axis_weights.asDiagonal() * M;
  const MatrixX K = range_basis(WM, dof);
  const MatrixX A = K * WM / sigma;  // dof × n
  const VectorX Ah = A * u_h;
  const double dual_tol = o.double_precision ? o.wls.dual_tolerance
                                             : std::max(o.wls.dual_tolerance, kCAllocatorFloatDualTolerance);

  CAllocatorFiles f;
  f.config_hash = fnv1a64_hex(config_file_text(c));
  f.dof = dof;
  const CAllocatorData data{c, o, p, comment_text(c.name()), f.config_hash, p.real, n, dof, mp, M, t_h, C, u_h, sigma,
                            K, A, Ah, dual_tol};
  f.header = header_text(data);
  f.source = source_text(data);
  return f;
}

}  // namespace dodeca::io
