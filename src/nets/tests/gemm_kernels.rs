//! The packed GEMM kernels: SIMD against the portable reference, and the batch-1 zero-skipping
//! path at its edges.

/// The SIMD kernels (whichever this CPU runs) match the portable kernel bit for bit for every
/// residual mode, odd widths (16-wide tail panels), batch sizes and zero densities: results
/// do not depend on the CPU. On an AVX-512 machine this also checks both AVX-512 paths.
#[test]
fn gemm_kernels_match_portable_reference() {
    use crate::nets::inference::gemm::{Kernel, Packed, Residual};
    let mut seed = 12345u64;
    let mut rnd = move || {
        seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((seed >> 33) as f64 / (1u64 << 31) as f64) - 0.5
    };
    for (ni, no) in [
        (7, 400),
        (400, 300),
        (128, 64),
        (50, 4),
        (100, 50),
        (64, 128),
    ] {
        let w: Vec<f64> = (0..ni * no).map(|_| rnd()).collect();
        let b: Vec<f64> = (0..no).map(|_| rnd()).collect();
        let l = Packed::new(ni, no, &w, &b);
        let portable = l.clone().with_kernel(Kernel::Portable);
        let avx2_fma = l.clone().with_kernel(Kernel::Avx2Fma);
        let ld = 416;
        // Densities below 3/4 send batch 1 through the zero-skipping kernel; 0.0 leaves no
        // nonzero input at all.
        for (n, density) in [1, 2, 3, 12, 25]
            .into_iter()
            .flat_map(|n| [(n, 1.0), (n, 0.5), (n, 0.1), (n, 0.0)])
        {
            let x: Vec<f32> = (0..n * ld)
                .map(|_| {
                    let v = rnd() as f32;
                    if rnd() + 0.5 < density {
                        v
                    } else {
                        0.0
                    }
                })
                .collect();
            let r: Vec<f32> = (0..n * ld).map(|_| rnd() as f32).collect();
            for mode in 0..3 {
                let relu = mode != 1;
                // The in-place mode adds the output's previous contents, a copy of `r`: the
                // reference runs add `r` as another buffer.
                let res = if mode > 0 {
                    Residual::Other(&r, ld)
                } else {
                    Residual::None
                };
                let mut want = r.clone();
                portable.apply(&x, ld, n, &mut want, ld, res, relu);
                let mut avx2 = r.clone();
                avx2_fma.apply(&x, ld, n, &mut avx2, ld, res, relu);
                let mut got = r.clone();
                let mode_res = match mode {
                    0 => Residual::None,
                    1 => Residual::Other(&r, ld),
                    _ => Residual::InPlace,
                };
                l.apply(&x, ld, n, &mut got, ld, mode_res, relu);
                for p in 0..n {
                    for o in 0..l.out_pad {
                        let a = want[p * ld + o];
                        for (what, b) in [("dispatch", got[p * ld + o]), ("avx2", avx2[p * ld + o])]
                        {
                            assert_eq!(
                                a.to_bits(),
                                b.to_bits(),
                                "{what} {ni}x{no} n={n} density={density} mode={mode} pose {p} out {o}: {a} vs {b}"
                            );
                        }
                        // A pose's answer does not depend on the batch it arrives in.
                        if mode != 2 {
                            let mut alone = r[p * ld..(p + 1) * ld].to_vec();
                            let x1 = &x[p * ld..(p + 1) * ld];
                            let r1 = &r[p * ld..(p + 1) * ld];
                            let res1 = if mode > 0 {
                                Residual::Other(r1, ld)
                            } else {
                                Residual::None
                            };
                            l.apply(x1, ld, 1, &mut alone, ld, res1, relu);
                            assert_eq!(alone[o].to_bits(), a.to_bits(), "batch {n} vs 1");
                        }
                        if o >= no && mode == 0 {
                            assert_eq!(got[p * ld + o], 0.0, "padded output must be 0");
                        }
                    }
                }
            }
        }
    }
}

/// Batch 1 with mostly zero inputs (the zero-skipping path) keeps the dense semantics for NaN
/// inputs and non-finite weights (0·inf = NaN), and wide layers (> 1024 inputs) stay dense.
#[test]
fn batch1_zero_skipping_keeps_dense_semantics_at_the_edges() {
    use crate::nets::inference::gemm::{Kernel, Packed, Residual};
    let same = |a: f32, b: f32| (a.is_nan() && b.is_nan()) || a.to_bits() == b.to_bits();
    let run = |l: &Packed, x: &[f32]| {
        let ld = x.len().max(l.out_pad);
        let mut x = x.to_vec();
        x.resize(ld, 0.0);
        let (mut want, mut got) = (vec![0f32; ld], vec![0f32; ld]);
        // No ReLU here: max(NaN, 0) is 0 in both kernels, which would hide a dropped NaN.
        let portable = l.clone().with_kernel(Kernel::Portable);
        portable.apply(&x, ld, 1, &mut want, ld, Residual::None, false);
        l.apply(&x, ld, 1, &mut got, ld, Residual::None, false);
        (want, got)
    };
    let (ni, no) = (40, 40);
    let w: Vec<f64> = (0..ni * no)
        .map(|k| ((k * 37 % 101) as f64 - 50.0) / 50.0)
        .collect();
    let b = vec![0.1; no];
    let mut x = vec![0f32; ni];
    x[3] = 0.5;
    x[17] = f32::NAN;
    let l = Packed::new(ni, no, &w, &b);
    let (want, got) = run(&l, &x);
    assert!(
        want[..no].iter().all(|v| v.is_nan()),
        "NaN input reaches every output"
    );
    assert!(want.iter().zip(&got).all(|(a, b)| same(*a, *b)));
    // An infinite weight on a zero input: the dense math gives NaN for its output.
    let mut w_inf = w.clone();
    w_inf[5 * ni + 9] = f64::INFINITY;
    x[17] = 0.0;
    let l = Packed::new(ni, no, &w_inf, &b);
    let (want, got) = run(&l, &x);
    assert!(want[5].is_nan());
    assert!(
        want.iter().zip(&got).all(|(a, b)| same(*a, *b)),
        "{:?} vs {:?}",
        &want[..8],
        &got[..8]
    );
    // Subnormal weights are flushed to zero at packing (they cost a microcode assist per
    // FMA): the result equals that of exact zeros, bit for bit.
    // All weights subnormal and no bias: unflushed, the sums would be subnormal but nonzero.
    let w_sub = vec![1e-40; ni * no];
    let w_zero = vec![0.0; ni * no];
    let x: Vec<f32> = (0..ni).map(|i| 1.0 + (i as f32 * 0.37).cos()).collect();
    let zero_bias = vec![0.0; no];
    let (_, got_sub) = run(&Packed::new(ni, no, &w_sub, &zero_bias), &x);
    let (_, got_zero) = run(&Packed::new(ni, no, &w_zero, &zero_bias), &x);
    assert_eq!(got_sub, got_zero);
    // Wider than the index buffer: dense path, same numbers.
    let (ni, no) = (1100, 16);
    let w: Vec<f64> = (0..ni * no)
        .map(|k| ((k * 13 % 97) as f64 - 48.0) / 480.0)
        .collect();
    let l = Packed::new(ni, no, &w, &vec![0.0; no]);
    let x: Vec<f32> = (0..ni)
        .map(|i| if i % 3 == 0 { (i as f32).sin() } else { 0.0 })
        .collect();
    let (want, got) = run(&l, &x);
    assert!(want.iter().zip(&got).all(|(a, b)| same(*a, *b)));
}
