/* SPDX-License-Identifier: BSD-3-Clause */
/* Vessel model: derivatives against central finite differences (Telemetron and the
   coupled ferry), the closed-form Telemetron model of docs/design.md §3, steady-state inverse,
   RK4 against a fine reference, and the vessel file parser. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <string.h>
#include <math.h>
#include <cmocka.h>
#include "vessel.h"

/* relative error with a floor at 1e-4 of the block's largest entry */
static double rel_err(const double *a, const double *b, int n)
{
    double mx = 0.0, worst = 0.0;
    int i;
    for (i = 0; i < n; i++) if (fabs(a[i]) > mx) mx = fabs(a[i]);
    for (i = 0; i < n; i++) {
        double den = fabs(a[i]) > 1e-4 * mx ? fabs(a[i]) : 1e-4 * mx;
        double e = den > 0.0 ? fabs(a[i] - b[i]) / den : fabs(a[i] - b[i]);
        if (e > worst) worst = e;
    }
    return worst;
}

static const double nus[4][5] = {
    { 5.0, 0.3, 0.05, 4000.0, 300.0 },
    { 1.2, -0.8, -0.2, -2000.0, -1500.0 },
    { 0.004, 0.002, 0.001, 100.0, 10.0 },   /* inside the smoothing band */
    { 9.0, 2.0, 0.25, 13000.0, 2500.0 },
};

static void check_nudot_derivs(const skerry_vessel_params *p)
{
    int c, i, j;
    for (c = 0; c < 4; c++) {
        double z[5], J[15], Jfd[15], f0[3];
        double lam[3] = { 0.7, -1.3, 2.1 }, H[9], Hfd[9];
        memcpy(z, nus[c], sizeof z);
        sk_vessel_nudot_jac(p, z, z + 3, f0, J);
        {   /* value matches the plain evaluation */
            double f1[3];
            sk_vessel_nudot(p, z, z + 3, f1);
            for (i = 0; i < 3; i++) assert_true(fabs(f1[i] - f0[i]) <= 1e-14 * (1 + fabs(f0[i])));
        }
        for (j = 0; j < 5; j++) {
            double zp[5], zm[5], fp[3], fm[3], hh = 1e-6 * (fabs(z[j]) > 1.0 ? fabs(z[j]) : 1.0);
            if (j < 3 && hh > 1e-5) hh = 1e-5;  /* stay well inside the smoothing scale */
            if (j < 3) hh = 1e-6;
            memcpy(zp, z, sizeof z); memcpy(zm, z, sizeof z);
            zp[j] += hh; zm[j] -= hh;
            sk_vessel_nudot(p, zp, zp + 3, fp);
            sk_vessel_nudot(p, zm, zm + 3, fm);
            for (i = 0; i < 3; i++) Jfd[i * 5 + j] = (fp[i] - fm[i]) / (2 * hh);
        }
        assert_true(rel_err(J, Jfd, 15) < 1e-5);
        /* Hessian of lam . nudot w.r.t. nu vs FD of the analytic gradient */
        sk_vessel_nudot_hess(p, z, lam, H);
        for (j = 0; j < 3; j++) {
            double zp[5], zm[5], Jp[15], Jm[15], fp[3], hh = 1e-6;
            memcpy(zp, z, sizeof z); memcpy(zm, z, sizeof z);
            zp[j] += hh; zm[j] -= hh;
            sk_vessel_nudot_jac(p, zp, zp + 3, fp, Jp);
            sk_vessel_nudot_jac(p, zm, zm + 3, fp, Jm);
            for (i = 0; i < 3; i++) {
                double gp = 0, gm = 0;
                int r;
                for (r = 0; r < 3; r++) { gp += lam[r] * Jp[r * 5 + i]; gm += lam[r] * Jm[r * 5 + i]; }
                Hfd[i * 3 + j] = (gp - gm) / (2 * hh);
            }
            /* tau enters linearly: d/dnu_j of d/dX must vanish */
            for (i = 3; i < 5; i++) {
                double gp = 0, gm = 0;
                int r;
                for (r = 0; r < 3; r++) { gp += lam[r] * Jp[r * 5 + i]; gm += lam[r] * Jm[r * 5 + i]; }
                assert_true(fabs(gp - gm) < 1e-12);
            }
        }
        assert_true(rel_err(H, Hfd, 9) < 1e-5);
        for (i = 0; i < 3; i++)
            for (j = 0; j < 3; j++) assert_true(fabs(H[i * 3 + j] - H[j * 3 + i]) <= 1e-12 * (1 + fabs(H[i * 3 + j])));
    }
}

static void check_rhs_derivs(const skerry_vessel_params *p)
{
    int c, i, j;
    for (c = 0; c < 4; c++) {
        double x[6] = { 100.0, -50.0, 0.7 + c, nus[c][0], nus[c][1], nus[c][2] };
        double XN[2] = { nus[c][3], nus[c][4] };
        double z[8], f[6], J[48], Jfd[48], H[64], Hfd[64];
        double lam[6] = { 0.3, -0.9, 1.7, 0.5, -2.0, 1.1 };
        memcpy(z, x, sizeof x); z[6] = XN[0]; z[7] = XN[1];
        sk_vessel_rhs_jac(p, x, XN, f, J);
        for (j = 0; j < 8; j++) {
            double zp[8], zm[8], fp[6], fm[6], hh = j >= 6 ? 1e-3 : 1e-6;
            memcpy(zp, z, sizeof z); memcpy(zm, z, sizeof z);
            zp[j] += hh; zm[j] -= hh;
            sk_vessel_rhs(p, zp, zp + 6, fp);
            sk_vessel_rhs(p, zm, zm + 6, fm);
            for (i = 0; i < 6; i++) Jfd[i * 8 + j] = (fp[i] - fm[i]) / (2 * hh);
        }
        assert_true(rel_err(J, Jfd, 48) < 1e-5);
        sk_vessel_rhs_hess(p, x, XN, lam, H);
        for (j = 0; j < 8; j++) {
            double zp[8], zm[8], fp[6], Jp[48], Jm[48], hh = j >= 6 ? 1e-3 : 1e-6;
            memcpy(zp, z, sizeof z); memcpy(zm, z, sizeof z);
            zp[j] += hh; zm[j] -= hh;
            sk_vessel_rhs_jac(p, zp, zp + 6, fp, Jp);
            sk_vessel_rhs_jac(p, zm, zm + 6, fp, Jm);
            for (i = 0; i < 8; i++) {
                double gp = 0, gm = 0;
                int r;
                for (r = 0; r < 6; r++) { gp += lam[r] * Jp[r * 8 + i]; gm += lam[r] * Jm[r * 8 + i]; }
                Hfd[i * 8 + j] = (gp - gm) / (2 * hh);
            }
        }
        assert_true(rel_err(H, Hfd, 64) < 1e-5);
    }
}

static void telemetron_derivatives_match_finite_differences(void **state)
{
    skerry_vessel_params p;
    (void)state;
    skerry_vessel_telemetron(&p);
    check_nudot_derivs(&p);
    check_rhs_derivs(&p);
}

static void ferry_derivatives_match_finite_differences(void **state)
{
    skerry_vessel_params p;
    (void)state;
    skerry_vessel_ferry(&p);
    assert_true(p.M[5] != 0.0 && p.M[5] == p.M[7]);     /* off-diagonal inertia */
    assert_true(p.D_lin[5] != 0.0 || p.D_abs[1][5] != 0.0);  /* coupled damping */
    check_nudot_derivs(&p);
    check_rhs_derivs(&p);
}

/* Closed form of docs/design.md §3 (with the same smooth |.|) */
static void telemetron_matches_design_table(void **state)
{
    skerry_vessel_params p;
    int c;
    (void)state;
    skerry_vessel_telemetron(&p);
    for (c = 0; c < 4; c++) {
        double u = nus[c][0], v = nus[c][1], r = nus[c][2], X = nus[c][3], N = nus[c][4];
        double e = 0.01, au = sqrt(u * u + e * e), av = sqrt(v * v + e * e);
        double d11 = 50 + 135 * au, d22 = 200 + 2000 * av, d33 = 1281 + 3224 * r * r;
        double ref[3], nd[3];
        ref[0] = (X - (-3980 * v * r) - d11 * u) / 3980;
        ref[1] = (0 - 3980 * u * r - d22 * v) / 3980;
        ref[2] = (N - 0.0 * u * v - d33 * r) / 19703;
        sk_vessel_nudot(&p, nus[c], nus[c] + 3, nd);
        assert_true(fabs(nd[0] - ref[0]) < 1e-12 * (1 + fabs(ref[0])));
        assert_true(fabs(nd[1] - ref[1]) < 1e-12 * (1 + fabs(ref[1])));
        assert_true(fabs(nd[2] - ref[2]) < 1e-12 * (1 + fabs(ref[2])));
    }
    assert_true(p.X_min_N == -6550 && p.X_max_N == 13100);
    assert_true(p.N_min_Nm == -2580 && p.N_max_Nm == 2580);
    assert_true(fabs(p.r_max_radps - 15 * 3.14159265358979323846 / 180) < 1e-15);
    assert_true(p.length_m == 8.45 && p.beam_m == 2.71);
    /* power at 5 m/s cruise: X u with X = d11 u ~ (50 + 135*5)*5*5 = 18 kW */
    {
        double v, XN[2];
        assert_int_equal(sk_vessel_steady_inputs(&p, 5.0, 0.0, &v, XN), 0);
        assert_true(fabs(XN[0] * 5.0 - 18125.0) < 2.0);
    }
}

static void minv_is_the_inverse(void **state)
{
    skerry_vessel_params p;
    int prof, i, j, k;
    (void)state;
    for (prof = 0; prof < 2; prof++) {
        if (prof) skerry_vessel_ferry(&p); else skerry_vessel_telemetron(&p);
        for (i = 0; i < 3; i++)
            for (j = 0; j < 3; j++) {
                double s = 0;
                for (k = 0; k < 3; k++) s += p.M[i * 3 + k] * p.Minv[k * 3 + j];
                assert_true(fabs(s - (i == j)) < 1e-12);
            }
    }
    p.M[1] = 5.0;   /* not symmetric */
    assert_int_equal(sk_vessel_prepare(&p), -1);
    skerry_vessel_telemetron(&p);
    p.M[8] = -1.0;  /* not positive definite */
    assert_int_equal(sk_vessel_prepare(&p), -1);
}

static void steady_inputs_zero_the_acceleration(void **state)
{
    skerry_vessel_params p;
    int prof, c;
    static const double ur[5][2] = { { 5, 0 }, { 5, 0.05 }, { 3, -0.1 }, { 0.5, 0.2 }, { 8, 0.02 } };
    (void)state;
    for (prof = 0; prof < 2; prof++) {
        if (prof) skerry_vessel_ferry(&p); else skerry_vessel_telemetron(&p);
        for (c = 0; c < 5; c++) {
            double v, XN[2], nu[3], nd[3];
            assert_int_equal(sk_vessel_steady_inputs(&p, ur[c][0], ur[c][1], &v, XN), 0);
            nu[0] = ur[c][0]; nu[1] = v; nu[2] = ur[c][1];
            sk_vessel_nudot(&p, nu, XN, nd);
            assert_true(fabs(nd[0]) < 1e-9 && fabs(nd[1]) < 1e-9 && fabs(nd[2]) < 1e-9);
        }
    }
    {
        double v, XN[2];
        skerry_vessel_telemetron(&p);
        assert_int_equal(sk_vessel_steady_inputs(&p, NAN, 0.0, &v, XN), -1);
    }
}

static void rk4_converges_to_fine_solution(void **state)
{
    skerry_vessel_params p;
    double x0[6] = { 0, 0, 0.3, 2.0, 0.1, 0.05 }, XN[2] = { 1200, 300 };
    double a[6], b[6], ref[6];
    double ea = 0, eb = 0;
    int i;
    (void)state;
    skerry_vessel_ferry(&p);
    sk_vessel_rk4(&p, x0, XN, 10.0, 4000, ref);
    sk_vessel_rk4(&p, x0, XN, 10.0, 10, a);
    sk_vessel_rk4(&p, x0, XN, 10.0, 20, b);
    for (i = 0; i < 6; i++) { ea = fmax(ea, fabs(a[i] - ref[i])); eb = fmax(eb, fabs(b[i] - ref[i])); }
    /* fourth order: halving the step cuts the error about 16x */
    if (!(ea < 5e-2)) fail_msg("ea %g eb %g ref %g %g %g %g %g %g", ea, eb, ref[0], ref[1], ref[2], ref[3], ref[4], ref[5]);
    if (!(eb < ea / 10.0)) fail_msg("ea %g eb %g", ea, eb);
    /* straight run: heading 0, no yaw: north' = u */
    {
        double x1[6] = { 0, 0, 0, 5, 0, 0 }, v, U[2], out[6];
        skerry_vessel_telemetron(&p);
        assert_int_equal(sk_vessel_steady_inputs(&p, 5.0, 0.0, &v, U), 0);
        sk_vessel_rk4(&p, x1, U, 100.0, 70, out);
        assert_true(fabs(out[0] - 500.0) < 1e-8 && fabs(out[1]) < 1e-10 && fabs(out[3] - 5) < 1e-10);
    }
}

static const char ferry_text[] =
    "# ferry-like test vessel\n"
    "name testferry\n"
    "M 2390 0 0  0 2983 215  0 215 3466\n"
    "D_lin 80 160 420   # diagonal form\n"
    "D_abs_u 190 0 0 0 0 0 0 0 0\n"
    "D_abs_v 0 0 0 0 900 60 0 60 110\n"
    "D_sq_r 0 0 0 0 0 40 0 40 900\n"
    "X_min_N -800\nX_max_N 1600\nN_min_Nm -900\nN_max_Nm 900\n"
    "u_min_mps 0\nu_max_mps 3\nv_max_mps 1.5\nr_max_degps 20\n"
    "length_m 5\nbeam_m 2.8\neps_abs_mps 0.01\n";

static void parser_reads_a_complete_file(void **state)
{
    skerry_vessel_params p, f;
    skerry_error err;
    (void)state;
    assert_int_equal(skerry_vessel_parse(&p, ferry_text, strlen(ferry_text), "f.vessel", &err), SKERRY_OK);
    skerry_vessel_ferry(&f);
    assert_string_equal(p.name, "testferry");
    assert_memory_equal(p.M, f.M, sizeof p.M);
    assert_true(p.D_lin[0] == 80 && p.D_lin[4] == 160 && p.D_lin[8] == 420 && p.D_lin[5] == 0);
    assert_memory_equal(p.D_abs[1], f.D_abs[1], sizeof p.D_abs[1]);
    assert_true(fabs(p.r_max_radps - f.r_max_radps) < 1e-15);
    assert_true(fabs(p.Minv[0] - 1.0 / 2390) < 1e-15);
    /* base profile plus an override */
    {
        const char *t = "base telemetron\nname tele2\nX_max_N 10000\n";
        assert_int_equal(skerry_vessel_parse(&p, t, strlen(t), "t", &err), SKERRY_OK);
        assert_string_equal(p.name, "tele2");
        assert_true(p.X_max_N == 10000 && p.M[8] == 19703 && p.D_sq[2][8] == 3224);
    }
}

static void expect_error(const char *text, int line, const char *needle)
{
    skerry_vessel_params p;
    skerry_error err;
    memset(&p, 0x5a, sizeof p);
    assert_int_equal(skerry_vessel_parse(&p, text, strlen(text), "bad.vessel", &err), SKERRY_E_PARSE);
    assert_int_equal(err.line, line);
    assert_int_equal(err.status, SKERRY_E_PARSE);
    assert_non_null(strstr(err.msg, "bad.vessel"));
    if (!strstr(err.msg, needle)) fail_msg("message '%s' lacks '%s'", err.msg, needle);
    /* output untouched on error */
    assert_int_equal(((unsigned char *)&p)[0], 0x5a);
}

static void parser_errors_name_line_and_key(void **state)
{
    (void)state;
    expect_error("base telemetron\nfoo 3\n", 2, "key 'foo'");
    expect_error("base telemetron\nX_max_N abc\n", 2, "key 'X_max_N'");
    expect_error("base telemetron\nX_max_N 1 2\n", 2, "exactly one number");
    expect_error("base telemetron\nM 1 2 3 4\n", 2, "9 numbers");
    expect_error("base telemetron\nM 1 2 0 0 1 0 0 0 1\n", 2, "symmetric positive definite");
    expect_error("base telemetron\nX_max_N 1\nX_max_N 2\n", 3, "twice");
    expect_error("name x\nbase ferry\n", 2, "first key");
    expect_error("base boat\n", 1, "built-in");
    expect_error("M 1 1 1\n", 0, "key 'X_min_N': required");
    expect_error("base telemetron\nX_min_N 5\n", 2, "X_min_N");
    expect_error("base telemetron\nbeam_m -1\n", 2, "key 'beam_m': must be positive");
    expect_error("base telemetron\nr_max_degps nan\n", 2, "finite");
    {
        skerry_error err;
        skerry_vessel_params p;
        assert_int_equal(skerry_vessel_parse(NULL, "", 0, "x", &err), SKERRY_E_ARG);
        /* empty text without a base: the first required key is missing */
        assert_int_equal(skerry_vessel_parse(&p, "", 0, "x", &err), SKERRY_E_PARSE);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(telemetron_derivatives_match_finite_differences),
        cmocka_unit_test(ferry_derivatives_match_finite_differences),
        cmocka_unit_test(telemetron_matches_design_table),
        cmocka_unit_test(minv_is_the_inverse),
        cmocka_unit_test(steady_inputs_zero_the_acceleration),
        cmocka_unit_test(rk4_converges_to_fine_solution),
        cmocka_unit_test(parser_reads_a_complete_file),
        cmocka_unit_test(parser_errors_name_line_and_key),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
