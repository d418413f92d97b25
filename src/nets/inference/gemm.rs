//! f32 dense-layer kernels of the folded inference path: y = act(W x + b [+ r]) for one pose
//! (GEMV) or a block of poses (GEMM), with AVX-512, AVX2+FMA and portable variants chosen at
//! run time.
//!
//! Layout: outputs are padded to a multiple of 16 and split into panels of 32 outputs (the
//! last one may be 16 wide); each panel is stored [n_in][width] contiguously. A panel's
//! weights therefore stream linearly, one 64-byte cache line per AVX-512 vector, and one
//! broadcast input value feeds every vector of the panel.
//!
//! - GEMV (batch 1) is bound by streaming the weights from L2 (the Original net has ~830 KB
//!   of f32 weights): it walks four panels at once, so that 8 independent FMA chains cover the
//!   4-cycle FMA latency and the 4 streams keep the L2 prefetcher busy. Inputs that are exactly
//!   zero (ReLU outputs) need no weights: when at most 3/4 of the inputs are nonzero, the kernel
//!   streams only the rows of the nonzero ones (AVX-512 compare + compress builds the index
//!   list), so its cost depends on the input (measurements: `docs/nets.md`).
//! - GEMM (batch ≥ 2) is compute bound: a 12-pose × 32-output register tile (24 zmm
//!   accumulators) loads each weight vector once per 12 poses, so the FMA units, not the
//!   loads, limit it. A panel (n_in × 32 × 4 B ≤ 16 KB for the Improved/Focused widths)
//!   stays in L1 while all pose blocks of a chunk pass over it.
//!
//! Every kernel computes each output the same way: a chain of fused multiply-adds from 0 over
//! the inputs in increasing order, then + bias, + residual, ReLU. All three families (and both
//! AVX-512 batch paths) therefore give the same bits on every CPU, so a committed network's
//! answers, and the benchmark rows built from them, reproduce on any machine (tested bit for
//! bit against the portable kernel). Skipping an input that is exactly ±0 (batch 1) drops a
//! term that adds exactly ±0, which leaves a nonzero sum unchanged. This order differs from
//! libtorch's, so results agree with libtorch to f32 rounding (tests compare within 1e-4 rad),
//! not bit for bit.

/// Outputs per full panel (two AVX-512 vectors, four AVX2 vectors).
pub const PANEL: usize = 32;
/// Output padding granularity (one AVX-512 vector).
pub const PAD: usize = 16;
/// The kernel family of a layer: the best one this CPU runs (`Kernel::detect`), or a slower one
/// a test asks for to check the kernels a fast machine would skip.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kernel {
    Avx512,
    Avx2Fma,
    Portable,
}

impl Kernel {
    /// The fastest family this CPU supports.
    pub fn detect() -> Self {
        #[cfg(target_arch = "x86_64")]
        {
            if std::is_x86_feature_detected!("avx512f") {
                return Kernel::Avx512;
            }
            if std::is_x86_feature_detected!("avx2") && std::is_x86_feature_detected!("fma") {
                return Kernel::Avx2Fma;
            }
        }
        Kernel::Portable
    }

    /// `self` if this CPU runs it, else the portable kernel.
    pub fn if_supported(self) -> Self {
        #[cfg(target_arch = "x86_64")]
        {
            let runs = match self {
                Kernel::Avx512 => std::is_x86_feature_detected!("avx512f"),
                Kernel::Avx2Fma => {
                    std::is_x86_feature_detected!("avx2") && std::is_x86_feature_detected!("fma")
                }
                Kernel::Portable => true,
            };
            if runs {
                return self;
            }
        }
        Kernel::Portable
    }

    pub fn name(self) -> &'static str {
        match self {
            Kernel::Avx512 => "avx512",
            Kernel::Avx2Fma => "avx2+fma",
            Kernel::Portable => "portable",
        }
    }
}

/// The kernel family `apply` dispatches to on this CPU (for reports: timings depend on it).
pub fn kernel_name() -> &'static str {
    Kernel::detect().name()
}

/// Panels walked together by the batch-1 kernel (measured: 1 → 48 B/ns from L2, 2 → 55,
/// 3–4 → 92; more streams and FMA chains keep more L2 requests in flight).
const GEMV_GROUP: usize = 4;
/// Poses per GEMM register tile.
const TILE_POSES: usize = 12;
/// Widest layer input for which batch 1 looks for zero inputs (the index list lives on the
/// stack).
const SPARSE_MAX_INPUTS: usize = 1024;
/// Batch 1 skips zero inputs when at most NUM/DEN of them are nonzero. Skipping a zero input
/// x_i drops the exact term 0·w_i (only used when every weight is finite, so nothing else
/// changes but the rounding order); below this density the saved weight traffic outweighs the indexing.
const SPARSE_DENSITY_NUM: usize = 3;
const SPARSE_DENSITY_DEN: usize = 4;

/// Subnormal f32 values (|v| < 1.2e-38) become 0. Weight decay leaves some weights of trained
/// nets there (487 of 209,054 in one Original zoo member), and every FMA that meets one takes a
/// microcode assist on Intel cores: that member ran at half the batch-1024 throughput of the
/// upstream net with the same shapes. The change to any output is below 1e-35 in absolute
/// terms, far under f32 rounding of the sums.
#[inline]
fn flush_subnormal(v: f32) -> f32 {
    if v.is_subnormal() {
        0.0
    } else {
        v
    }
}

/// What is added to W x + b before the activation.
#[derive(Clone, Copy)]
pub enum Residual<'a> {
    None,
    /// Another buffer with the output's layout (rows of `ld` values).
    Other(&'a [f32], usize),
    /// The output buffer's own previous contents (an in-place residual add).
    InPlace,
}

/// One f32 dense layer packed into panels.
#[derive(Clone, Debug)]
pub struct Packed {
    pub n_in: usize,
    pub n_out: usize,
    /// n_out rounded up to PAD; the padded outputs compute to exactly 0 (zero weights and
    /// bias), so they can safely feed the next layer.
    pub out_pad: usize,
    w: Vec<f32>,
    bias: Vec<f32>,
    /// Every weight is finite, so a zero input contributes exactly 0 and may be skipped.
    finite: bool,
    /// The kernel family `apply` runs (the CPU's best unless a test chose another).
    kernel: Kernel,
}

impl Packed {
    /// From row-major f64 weights w[o * n_in + i] and bias b[o] (rounded to f32 here).
    pub fn new(n_in: usize, n_out: usize, w: &[f64], b: &[f64]) -> Self {
        assert_eq!(w.len(), n_in * n_out);
        assert_eq!(b.len(), n_out);
        let out_pad = n_out.div_ceil(PAD) * PAD;
        let mut packed = vec![0f32; n_in * out_pad];
        for (o0, pw) in panels(out_pad) {
            let base = o0 * n_in;
            for i in 0..n_in {
                for k in 0..pw {
                    let o = o0 + k;
                    if o < n_out {
                        packed[base + i * pw + k] = flush_subnormal(w[o * n_in + i] as f32);
                    }
                }
            }
        }
        let mut bias = vec![0f32; out_pad];
        for (d, s) in bias.iter_mut().zip(b) {
            *d = flush_subnormal(*s as f32);
        }
        let finite = packed.iter().all(|v| v.is_finite());
        Self {
            n_in,
            n_out,
            out_pad,
            w: packed,
            bias,
            finite,
            kernel: Kernel::detect(),
        }
    }

    /// The same layer run by `kernel` where this CPU supports it (else the portable kernel).
    pub fn with_kernel(mut self, kernel: Kernel) -> Self {
        self.kernel = kernel.if_supported();
        self
    }

    /// y[p] = act(W x[p] + b + r[p]) for n poses; row p of x starts at p·ldx, of y at p·ldy.
    #[allow(clippy::too_many_arguments)]
    pub fn apply(
        &self,
        x: &[f32],
        ldx: usize,
        n: usize,
        y: &mut [f32],
        ldy: usize,
        res: Residual,
        relu: bool,
    ) {
        if n == 0 {
            return;
        }
        // The kernels index through raw pointers; these checks make every access in bounds.
        assert!(ldx >= self.n_in && x.len() >= (n - 1) * ldx + self.n_in);
        assert!(ldy >= self.out_pad && y.len() >= (n - 1) * ldy + self.out_pad);
        let (r, ldr): (*const f32, usize) = match res {
            Residual::None => (std::ptr::null(), 0),
            Residual::Other(r, ld) => {
                assert!(ld >= self.out_pad && r.len() >= (n - 1) * ld + self.out_pad);
                (r.as_ptr(), ld)
            }
            Residual::InPlace => (y.as_ptr(), ldy),
        };
        let args = Args {
            x: x.as_ptr(),
            ldx,
            n,
            y: y.as_mut_ptr(),
            ldy,
            r,
            ldr,
            relu,
        };
        // SAFETY: bounds asserted above; `self.kernel` is one this CPU runs (`if_supported`).
        unsafe {
            match self.kernel {
                #[cfg(target_arch = "x86_64")]
                Kernel::Avx512 if n == 1 => self.gemv512(&args),
                #[cfg(target_arch = "x86_64")]
                Kernel::Avx512 => self.gemm512(&args),
                #[cfg(target_arch = "x86_64")]
                Kernel::Avx2Fma => self.gemv_avx2(&args),
                _ => self.apply_scalar(&args),
            }
        }
    }

    /// Portable kernel, with the SIMD kernels' arithmetic (see the module docs): a fused
    /// multiply-add chain from 0 in input order, then bias, residual and ReLU.
    unsafe fn apply_scalar(&self, a: &Args) {
        let mut acc = [0f32; PANEL];
        for p in 0..a.n {
            let x = std::slice::from_raw_parts(a.x.add(p * a.ldx), self.n_in);
            for (o0, pw) in panels(self.out_pad) {
                let tile = &self.w[o0 * self.n_in..(o0 + pw) * self.n_in];
                let acc = &mut acc[..pw];
                acc.fill(0.0);
                for (i, &xi) in x.iter().enumerate() {
                    for (s, w) in acc.iter_mut().zip(&tile[i * pw..(i + 1) * pw]) {
                        *s = w.mul_add(xi, *s);
                    }
                }
                for (k, s) in acc.iter().enumerate() {
                    let mut v = *s + self.bias[o0 + k];
                    if !a.r.is_null() {
                        v += *a.r.add(p * a.ldr + o0 + k);
                    }
                    // As `max_ps(v, 0)`: NaN and -0 become +0.
                    if a.relu && (v.is_nan() || v <= 0.0) {
                        v = 0.0;
                    }
                    *a.y.add(p * a.ldy + o0 + k) = v;
                }
            }
        }
    }
}

/// Raw kernel arguments (validated by `Packed::apply`).
struct Args {
    x: *const f32,
    ldx: usize,
    n: usize,
    y: *mut f32,
    ldy: usize,
    r: *const f32,
    ldr: usize,
    relu: bool,
}

/// (first output, width) of each panel of a layer with `out_pad` outputs.
fn panels(out_pad: usize) -> impl Iterator<Item = (usize, usize)> {
    (0..out_pad)
        .step_by(PANEL)
        .map(move |o0| (o0, PANEL.min(out_pad - o0)))
}

#[cfg(target_arch = "x86_64")]
// Index loops over the const-sized accumulator arrays mirror the register tile and unroll
// fully; iterator chains over two arrays at once would obscure that.
#[allow(clippy::needless_range_loop)]
mod x86 {
    use super::*;
    use std::arch::x86_64::*;

    /// Writes the indices i < n with x[i] != 0 to the front of idx (in increasing order) and
    /// returns their count; 16 inputs per step with a compare mask and an in-register
    /// compress followed by a full 16-lane store (a compress straight to memory is microcoded
    /// and slow on some CPUs). Lanes past the count are scratch, hence the 16 spare entries.
    #[target_feature(enable = "avx512f")]
    unsafe fn nonzero_indices512(x: *const f32, n: usize, idx: *mut u32) -> usize {
        debug_assert!(n <= SPARSE_MAX_INPUTS);
        let zero = _mm512_setzero_ps();
        let step = _mm512_set1_epi32(16);
        let mut lane = _mm512_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15);
        let mut count = 0usize;
        let mut i = 0;
        while i < n {
            let live: __mmask16 = if n - i >= 16 {
                0xffff
            } else {
                (1u16 << (n - i)) - 1
            };
            let v = _mm512_maskz_loadu_ps(live, x.add(i));
            // NaN compares unordered-not-equal, so it counts as nonzero and propagates.
            let nz = _mm512_mask_cmp_ps_mask::<_CMP_NEQ_UQ>(live, v, zero);
            let packed = _mm512_maskz_compress_epi32(nz, lane);
            _mm512_storeu_si512(idx.add(count).cast(), packed);
            count += nz.count_ones() as usize;
            lane = _mm512_add_epi32(lane, step);
            i += 16;
        }
        count
    }

    /// The input rows a batch-1 kernel visits, in order; each is < n_in.
    trait InputRows {
        fn count(&self) -> usize;
        /// # Safety
        /// `j < self.count()`.
        unsafe fn row(&self, j: usize) -> usize;
    }

    /// Every input row 0..n (the dense kernel).
    struct AllRows(usize);

    impl InputRows for AllRows {
        #[inline(always)]
        fn count(&self) -> usize {
            self.0
        }
        #[inline(always)]
        unsafe fn row(&self, j: usize) -> usize {
            j
        }
    }

    /// The rows of the nonzero inputs (from `nonzero_indices512`).
    struct ListedRows<'a>(&'a [u32]);

    impl InputRows for ListedRows<'_> {
        #[inline(always)]
        fn count(&self) -> usize {
            self.0.len()
        }
        #[inline(always)]
        unsafe fn row(&self, j: usize) -> usize {
            *self.0.get_unchecked(j) as usize
        }
    }

    impl Packed {
        /// Batch 1: groups of up to four full panels, then the 16-wide tail panel if any.
        /// When enough inputs are exactly zero (ReLU outputs of the previous layer), only
        /// the weight rows of the nonzero inputs are streamed (`ListedRows`); otherwise all
        /// of them (`AllRows`). One kernel serves both.
        #[target_feature(enable = "avx512f")]
        pub(super) unsafe fn gemv512(&self, a: &Args) {
            if self.finite && self.n_in <= SPARSE_MAX_INPUTS {
                // Uninitialised on purpose: zeroing 4 KB per layer call would cost more than
                // the scan; only the first `nnz` entries, all written, are read.
                let mut idx = std::mem::MaybeUninit::<[u32; SPARSE_MAX_INPUTS + 16]>::uninit();
                let base = idx.as_mut_ptr().cast::<u32>();
                let nnz = nonzero_indices512(a.x, self.n_in, base);
                if nnz * SPARSE_DENSITY_DEN <= self.n_in * SPARSE_DENSITY_NUM {
                    let rows = ListedRows(std::slice::from_raw_parts(base, nnz));
                    self.gemv512_rows(a, &rows);
                    return;
                }
            }
            self.gemv512_rows(a, &AllRows(self.n_in));
        }

        #[inline]
        #[target_feature(enable = "avx512f")]
        unsafe fn gemv512_rows<R: InputRows>(&self, a: &Args, rows: &R) {
            let full = self.out_pad / PANEL;
            let mut p = 0;
            while p < full {
                let g = (full - p).min(GEMV_GROUP);
                let o0 = p * PANEL;
                match g {
                    4 => self.gemv512_group::<4, R>(a, o0, rows),
                    3 => self.gemv512_group::<3, R>(a, o0, rows),
                    2 => self.gemv512_group::<2, R>(a, o0, rows),
                    _ => self.gemv512_group::<1, R>(a, o0, rows),
                }
                p += g;
            }
            if !self.out_pad.is_multiple_of(PANEL) {
                self.gemv512_tail(a, full * PANEL, rows);
            }
        }

        /// G full panels at o0 over the input rows `rows`: one FMA chain per output vector
        /// (2·G independent chains), summed in input order like every other kernel.
        #[inline]
        #[target_feature(enable = "avx512f")]
        unsafe fn gemv512_group<const G: usize, R: InputRows>(
            &self,
            a: &Args,
            o0: usize,
            rows: &R,
        ) {
            let k = self.n_in;
            let x = a.x;
            let w = self.w.as_ptr().add(o0 * k);
            let zero = _mm512_setzero_ps();
            let mut acc = [[zero; 2]; G];
            for j in 0..rows.count() {
                let i = rows.row(j);
                let xb = _mm512_set1_ps(*x.add(i));
                for g in 0..G {
                    let r = w.add(g * PANEL * k + i * PANEL);
                    for v in 0..2 {
                        acc[g][v] = _mm512_fmadd_ps(_mm512_loadu_ps(r.add(16 * v)), xb, acc[g][v]);
                    }
                }
            }
            for g in 0..G {
                for v in 0..2 {
                    self.finish512(a, 0, o0 + g * PANEL + 16 * v, acc[g][v]);
                }
            }
        }

        /// The 16-wide last panel at batch 1: one chain in input order.
        #[inline]
        #[target_feature(enable = "avx512f")]
        unsafe fn gemv512_tail<R: InputRows>(&self, a: &Args, o0: usize, rows: &R) {
            let k = self.n_in;
            let w = self.w.as_ptr().add(o0 * k);
            let mut acc = _mm512_setzero_ps();
            for j in 0..rows.count() {
                let i = rows.row(j);
                let xv = _mm512_set1_ps(*a.x.add(i));
                acc = _mm512_fmadd_ps(_mm512_loadu_ps(w.add(i * PAD)), xv, acc);
            }
            self.finish512(a, 0, o0, acc);
        }

        /// Adds bias and residual, applies ReLU and stores 16 outputs of pose p.
        #[inline]
        #[target_feature(enable = "avx512f")]
        unsafe fn finish512(&self, a: &Args, p: usize, off: usize, s: __m512) {
            let mut s = _mm512_add_ps(s, _mm512_loadu_ps(self.bias.as_ptr().add(off)));
            if !a.r.is_null() {
                s = _mm512_add_ps(s, _mm512_loadu_ps(a.r.add(p * a.ldr + off)));
            }
            if a.relu {
                s = _mm512_max_ps(s, _mm512_setzero_ps());
            }
            _mm512_storeu_ps(a.y.add(p * a.ldy + off), s);
        }

        /// Batch ≥ 2: for each panel, register tiles of 12 (then 8, 4, 2, 1) poses.
        #[target_feature(enable = "avx512f")]
        pub(super) unsafe fn gemm512(&self, a: &Args) {
            for (o0, pw) in panels(self.out_pad) {
                let mut p = 0;
                while p < a.n {
                    let rem = a.n - p;
                    let np = match rem {
                        r if r >= TILE_POSES => TILE_POSES,
                        r if r >= 8 => 8,
                        r if r >= 4 => 4,
                        r if r >= 2 => 2,
                        _ => 1,
                    };
                    match (np, pw == PANEL) {
                        (12, true) => self.tile512::<12, 2>(a, p, o0),
                        (8, true) => self.tile512::<8, 2>(a, p, o0),
                        (4, true) => self.tile512::<4, 2>(a, p, o0),
                        (2, true) => self.tile512::<2, 2>(a, p, o0),
                        (_, true) => self.tile512::<1, 2>(a, p, o0),
                        (12, false) => self.tile512::<12, 1>(a, p, o0),
                        (8, false) => self.tile512::<8, 1>(a, p, o0),
                        (4, false) => self.tile512::<4, 1>(a, p, o0),
                        (2, false) => self.tile512::<2, 1>(a, p, o0),
                        (_, false) => self.tile512::<1, 1>(a, p, o0),
                    }
                    p += np;
                }
            }
        }

        /// NP poses × 16·V outputs; the panel at o0 is 16·V wide.
        #[inline]
        #[target_feature(enable = "avx512f")]
        unsafe fn tile512<const NP: usize, const V: usize>(&self, a: &Args, p0: usize, o0: usize) {
            let k = self.n_in;
            let w = self.w.as_ptr().add(o0 * k);
            let zero = _mm512_setzero_ps();
            let mut acc = [[zero; V]; NP];
            let mut xr = [std::ptr::null::<f32>(); NP];
            for (p, r) in xr.iter_mut().enumerate() {
                *r = a.x.add((p0 + p) * a.ldx);
            }
            for i in 0..k {
                let row = w.add(i * 16 * V);
                let mut wv = [zero; V];
                for (v, wr) in wv.iter_mut().enumerate() {
                    *wr = _mm512_loadu_ps(row.add(16 * v));
                }
                for p in 0..NP {
                    let xb = _mm512_set1_ps(*xr[p].add(i));
                    for v in 0..V {
                        acc[p][v] = _mm512_fmadd_ps(wv[v], xb, acc[p][v]);
                    }
                }
            }
            for (p, row) in acc.iter().enumerate() {
                for (v, s) in row.iter().enumerate() {
                    self.finish512(a, p0 + p, o0 + 16 * v, *s);
                }
            }
        }

        /// AVX2 path (no AVX-512): per pose, two panels (8 ymm accumulators) at a time.
        #[target_feature(enable = "avx2,fma")]
        pub(super) unsafe fn gemv_avx2(&self, a: &Args) {
            let k = self.n_in;
            let zero = _mm256_setzero_ps();
            for p in 0..a.n {
                let x = a.x.add(p * a.ldx);
                let mut o = 0;
                while o < self.out_pad {
                    // The next one or two panels (no allocation on this per-pose path).
                    let first = (o, PANEL.min(self.out_pad - o));
                    let second = (o + PANEL, PANEL.min(self.out_pad.saturating_sub(o + PANEL)));
                    let pair: &[(usize, usize)] = if second.1 > 0 {
                        &[first, second]
                    } else {
                        &[first]
                    };
                    o += 2 * PANEL;
                    // Up to 2 panels × 4 vectors; a 16-wide panel uses 2 of its 4.
                    let mut acc = [[zero; 4]; 2];
                    for i in 0..k {
                        let xb = _mm256_set1_ps(*x.add(i));
                        for (g, &(o0, pw)) in pair.iter().enumerate() {
                            let row = self.w.as_ptr().add(o0 * k + i * pw);
                            for v in 0..pw / 8 {
                                acc[g][v] =
                                    _mm256_fmadd_ps(_mm256_loadu_ps(row.add(8 * v)), xb, acc[g][v]);
                            }
                        }
                    }
                    for (g, &(o0, pw)) in pair.iter().enumerate() {
                        for v in 0..pw / 8 {
                            let off = o0 + 8 * v;
                            let mut s = _mm256_add_ps(
                                acc[g][v],
                                _mm256_loadu_ps(self.bias.as_ptr().add(off)),
                            );
                            if !a.r.is_null() {
                                s = _mm256_add_ps(s, _mm256_loadu_ps(a.r.add(p * a.ldr + off)));
                            }
                            if a.relu {
                                s = _mm256_max_ps(s, zero);
                            }
                            _mm256_storeu_ps(a.y.add(p * a.ldy + off), s);
                        }
                    }
                }
            }
        }
    }
}
