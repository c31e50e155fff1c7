//! The Newton step of the interior-point method, by a Riccati recursion in `O(N n³)`.
//!
//! Each step solves the equality-constrained quadratic program
//!
//! ```text
//! min  Σ_k ½ y_kᵀ H_k y_k + (g_k + h_k Δt)ᵀ y_k + ½ h_tt Δt² − g_t Δt
//! s.t. ζ_{k+1} = A_k ζ_k + B_k μ_k + e_k,   ζ_0 = 0,   ζ_N = 0,
//! ```
//!
//! for `y_k = (ζ_k, μ_k)` and the margin step `Δt`, with `H_k = [[Q_k, s_k], [s_kᵀ, r_k]]`
//! (`r_k > 0`: every input is bounded). For fixed `Δt` and a terminal multiplier `ρ`
//! (cost `ρᵀ ζ_N`), dynamic programming gives the cost-to-go `½ζᵀP_kζ + p_kᵀζ`:
//!
//! ```text
//! P_N = 0, p_N = ρ;   m = P_{k+1} e_k + p_{k+1};
//! H_uu = r_k + B_kᵀ P_{k+1} B_k,   H_ux = s_k + A_kᵀ P_{k+1} B_k,   K_k = −H_ux / H_uu,
//! μ_k = K_kᵀ ζ_k + κ_k,   κ_k = −(g_{k,u} + B_kᵀ m) / H_uu,
//! P_k = Q_k + A_kᵀ P_{k+1} A_k − H_ux H_uxᵀ / H_uu,   p_k = g_{k,x} + A_kᵀ m + H_ux κ_k,
//! ```
//!
//! and the multiplier of the dynamics row `k` is `ν_k = −(P_{k+1} ζ_{k+1} + p_{k+1})`. The
//! solution is affine in `(Δt, ρ)`; the two conditions left, `ζ_N = 0` and stationarity in
//! `Δt`, form a symmetric `(n+1)×(n+1)` system whose coefficients come out of the same
//! backward sweep: with the closed-loop maps `Φ_k = (A_k + B_k K_kᵀ)ᵀ Φ_{k+1}`, `Φ_N = I`,
//! and `v_k = Φ_{k+1}ᵀ B_k`,
//!
//! ```text
//! ∂ζ_N/∂ρ = −Σ_k v_k v_kᵀ / H_uu,    ∂ζ_N/∂Δt = Σ_k v_k κ_k^t,    hᵀ ∂y/∂Δt = −Σ_k (g_{k,u}^t)² / H_uu,
//! ```
//!
//! (superscript `t`: the recursion for the gradient `h`, no offsets, `ρ = 0`), and
//! `hᵀ ∂y/∂ρ = (∂ζ_N/∂Δt)ᵀ` by symmetry of the KKT matrix.

use super::stages::{Matrix, Stage, StageLp, Vector};
use nalgebra::linalg::FullPivLU;
use nalgebra::{DMatrix, DVector, Dyn};

/// The quadratic part of the step problem: per stage `Q_k`, `s_k`, `r_k` and the coupling
/// `h_k` with `Δt`, and `h_tt`.
#[derive(Debug, Clone)]
pub(super) struct Hessian<const N: usize> {
    pub q: Vec<Matrix<N>>,
    pub s: Vec<Vector<N>>,
    pub r: Vec<f64>,
    pub h: Vec<Stage<N>>,
    pub h_tt: f64,
}

impl<const N: usize> Hessian<N> {
    /// `Gᵀ diag(σ) G` for the rows `a_rᵀ y_k − w_r t` of `lp`.
    pub fn assemble(&mut self, lp: &StageLp<N>, sigma: &[f64]) {
        self.h_tt = 0.0;
        for k in 0..lp.horizon {
            let (mut q, mut s, mut r) = (Matrix::<N>::zeros(), Vector::<N>::zeros(), 0.0);
            let mut h = Stage::zero();
            for row in lp.rows_of(k) {
                let (sg, w, a) = (sigma[row], lp.weight[row], &lp.coef[row]);
                match lp.single[row] {
                    Some(j) if j < N => q[(j, j)] += sg * a.x[j] * a.x[j],
                    Some(_) => r += sg * a.u * a.u,
                    None => {
                        q += a.x * (a.x.transpose() * sg);
                        s += a.x * (a.u * sg);
                        r += a.u * a.u * sg;
                    }
                }
                h.x -= a.x * (sg * w);
                h.u -= a.u * sg * w;
                self.h_tt += sg * w * w;
            }
            (self.q[k], self.s[k], self.r[k], self.h[k]) = (q, s, r, h);
        }
    }

    /// Zeros for `horizon` stages.
    pub fn new(horizon: usize) -> Self {
        Hessian {
            q: vec![Matrix::zeros(); horizon],
            s: vec![Vector::zeros(); horizon],
            r: vec![0.0; horizon],
            h: vec![Stage::zero(); horizon],
            h_tt: 0.0,
        }
    }
}

/// The factorization: gains per stage and the `(n+1)×(n+1)` system.
#[derive(Debug, Clone)]
pub(super) struct Factor<const N: usize> {
    p_next: Vec<Matrix<N>>,
    gain: Vec<Vector<N>>,
    h_ux: Vec<Vector<N>>,
    h_uu: Vec<f64>,
    schur: DMatrix<f64>,
    /// The equilibration `D` of the system: `(D⁻¹ S D⁻¹)(D x) = D⁻¹ b`, with `D_ii` the root
    /// of `|S_ii|` (1 where that is 0), which its entries need on long horizons (they span
    /// over 15 orders of magnitude when the position's scale dwarfs the swing's).
    schur_scale: DVector<f64>,
    /// The equilibrated system's LU factors (full pivoting), once per factorization.
    schur_lu: Option<FullPivLU<f64, Dyn, Dyn>>,
}

/// The right-hand side of one step problem: the linear terms `g_k` (of `y_k`) and `−g_t`
/// (of `Δt`), and the offsets `e_k`. Its solution satisfies `H Δx + Eᵀν = (−g, g_t)` and
/// `E Δx = e`.
pub(super) struct StepRhs<'a, const N: usize> {
    pub g: &'a [Stage<N>],
    pub g_t: f64,
    pub e: &'a [Vector<N>],
}

/// The solution: `y`, `Δt` and the multipliers `ν`.
pub(super) struct Step<const N: usize> {
    pub y: Vec<Stage<N>>,
    pub t: f64,
    pub nu: Vec<Vector<N>>,
}

impl<const N: usize> Step<N> {
    pub fn new(horizon: usize) -> Self {
        Step {
            y: vec![Stage::zero(); horizon],
            t: 0.0,
            nu: vec![Vector::zeros(); horizon],
        }
    }
}

impl<const N: usize> Factor<N> {
    pub fn new(horizon: usize) -> Self {
        Factor {
            p_next: vec![Matrix::zeros(); horizon],
            gain: vec![Vector::zeros(); horizon],
            h_ux: vec![Vector::zeros(); horizon],
            h_uu: vec![0.0; horizon],
            schur: DMatrix::zeros(N + 1, N + 1),
            schur_scale: DVector::from_element(N + 1, 1.0),
            schur_lu: None,
        }
    }

    /// The backward sweep for `hess`; `false` if a pivot `H_uu` is not positive.
    pub fn factor(&mut self, lp: &StageLp<N>, hess: &Hessian<N>) -> bool {
        let mut p = Matrix::<N>::zeros();
        let mut phi = Matrix::<N>::identity();
        let mut p_t = Vector::<N>::zeros();
        let (mut m_rho, mut zn_t, mut hdz_t) = (Matrix::<N>::zeros(), Vector::<N>::zeros(), 0.0);
        for k in (0..lp.horizon).rev() {
            let (a, b) = (&lp.a[k], &lp.b[k]);
            self.p_next[k] = p;
            let pb = p * b;
            let h_uu = hess.r[k] + b.dot(&pb);
            if !(h_uu > 0.0 && h_uu.is_finite()) {
                return false;
            }
            let h_ux = hess.s[k] + a.transpose() * pb;
            let gain = -h_ux / h_uu;
            let g_u = hess.h[k].u + b.dot(&p_t);
            let kappa_t = -g_u / h_uu;
            let v = phi.transpose() * b;
            m_rho -= v * (v.transpose() / h_uu);
            zn_t += v * kappa_t;
            hdz_t -= g_u * g_u / h_uu;
            (self.h_ux[k], self.h_uu[k], self.gain[k]) = (h_ux, h_uu, gain);
            if k > 0 {
                p_t = hess.h[k].x + a.transpose() * p_t + h_ux * kappa_t;
                // Joseph form: a sum of positive semidefinite terms, so rounding cannot make
                // P indefinite when the weights σ span many orders of magnitude.
                let closed = a + b * gain.transpose();
                let sk = hess.s[k] * gain.transpose();
                let stage = hess.q[k] + sk + sk.transpose() + gain * (gain.transpose() * hess.r[k]);
                let next = stage + closed.transpose() * p * closed;
                p = (next + next.transpose()) * 0.5;
                phi = closed.transpose() * phi;
            }
        }
        let schur = &mut self.schur;
        schur[(0, 0)] = hess.h_tt + hdz_t;
        for i in 0..N {
            schur[(0, i + 1)] = zn_t[i];
            schur[(i + 1, 0)] = zn_t[i];
            for j in 0..N {
                schur[(i + 1, j + 1)] = m_rho[(i, j)];
            }
        }
        for i in 0..=N {
            let d = schur[(i, i)].abs().sqrt();
            self.schur_scale[i] = if d > 0.0 && d.is_finite() { d } else { 1.0 };
        }
        let d = &self.schur_scale;
        let equilibrated = DMatrix::from_fn(N + 1, N + 1, |i, j| schur[(i, j)] / (d[i] * d[j]));
        self.schur_lu = Some(equilibrated.full_piv_lu());
        true
    }

    /// The backward pass for gradients `g`, offsets `e` and terminal multiplier `rho`:
    /// `κ_k` and `p_{k+1}` for every stage.
    fn backward(
        &self,
        lp: &StageLp<N>,
        g: &[Stage<N>],
        e: &[Vector<N>],
        rho: Vector<N>,
        kappa: &mut [f64],
        p_next: &mut [Vector<N>],
    ) {
        let mut p = rho;
        for k in (0..lp.horizon).rev() {
            p_next[k] = p;
            let m = self.p_next[k] * e[k] + p;
            let kap = -(g[k].u + lp.b[k].dot(&m)) / self.h_uu[k];
            kappa[k] = kap;
            if k > 0 {
                p = g[k].x + lp.a[k].transpose() * m + self.h_ux[k] * kap;
            }
        }
    }

    /// The forward pass without the solution: `hᵀ y` and `ζ_N`.
    fn forward_summary(
        &self,
        lp: &StageLp<N>,
        hess: &Hessian<N>,
        e: &[Vector<N>],
        kappa: &[f64],
    ) -> (f64, Vector<N>) {
        let mut x = Vector::<N>::zeros();
        let mut h_dot = 0.0;
        for k in 0..lp.horizon {
            let u = self.gain[k].dot(&x) + kappa[k];
            h_dot += hess.h[k].x.dot(&x) + hess.h[k].u * u;
            x = lp.a[k] * x + lp.b[k] * u + e[k];
        }
        (h_dot, x)
    }

    /// The forward pass: fills `step.y` and `step.nu`.
    fn forward(
        &self,
        lp: &StageLp<N>,
        e: &[Vector<N>],
        kappa: &[f64],
        p_next: &[Vector<N>],
        step: &mut Step<N>,
    ) {
        let mut x = Vector::<N>::zeros();
        for k in 0..lp.horizon {
            let u = self.gain[k].dot(&x) + kappa[k];
            step.y[k] = Stage { x, u };
            x = lp.a[k] * x + lp.b[k] * u + e[k];
            step.nu[k] = -(self.p_next[k] * x + p_next[k]);
        }
    }

    /// Solves the `(n+1)×(n+1)` system for the right-hand side `b`, equilibrated
    /// (`Factor::schur_scale`).
    fn terminal(&self, b: &DVector<f64>) -> Option<DVector<f64>> {
        let d = &self.schur_scale;
        let sol = self.schur_lu.as_ref()?.solve(&b.component_div(d))?;
        let sol = sol.component_div(d);
        sol.iter().all(|v| v.is_finite()).then_some(sol)
    }

    /// Solves the step problem for `rhs` into `step`; `false` if the small system is
    /// singular (the target cannot be reached in this horizon).
    pub fn solve(
        &self,
        lp: &StageLp<N>,
        hess: &Hessian<N>,
        rhs: &StepRhs<N>,
        work: &mut Work<N>,
        step: &mut Step<N>,
    ) -> bool {
        let zero = Vector::<N>::zeros();
        self.backward(lp, rhs.g, rhs.e, zero, &mut work.kappa, &mut work.p);
        let (h_dot, zn) = self.forward_summary(lp, hess, rhs.e, &work.kappa);
        let mut b = DVector::zeros(N + 1);
        b[0] = rhs.g_t - h_dot;
        for i in 0..N {
            b[i + 1] = -zn[i];
        }
        let Some(sol) = self.terminal(&b) else {
            return false;
        };
        let dt = sol[0];
        let rho = Vector::<N>::from_fn(|i, _| sol[i + 1]);
        for (k, g) in rhs.g.iter().enumerate() {
            work.g[k] = Stage {
                x: g.x + hess.h[k].x * dt,
                u: g.u + hess.h[k].u * dt,
            };
        }
        self.backward(lp, &work.g, rhs.e, rho, &mut work.kappa, &mut work.p);
        self.forward(lp, rhs.e, &work.kappa, &work.p, step);
        step.t = dt;
        true
    }
}

/// Scratch space for [`Factor::solve`].
pub(super) struct Work<const N: usize> {
    kappa: Vec<f64>,
    p: Vec<Vector<N>>,
    g: Vec<Stage<N>>,
}

impl<const N: usize> Work<N> {
    pub fn new(horizon: usize) -> Self {
        Work {
            kappa: vec![0.0; horizon],
            p: vec![Vector::zeros(); horizon],
            g: vec![Stage::zero(); horizon],
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::DMatrix;

    /// Deterministic numbers in (−1, 1).
    struct Numbers(u64);
    impl Numbers {
        fn next(&mut self) -> f64 {
            self.0 = self
                .0
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (self.0 >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
        }
    }

    /// A small random step problem: stage Hessians `Σ σ a aᵀ` over random rows.
    fn problem(
        horizon: usize,
        seed: u64,
    ) -> (StageLp<3>, Hessian<3>, Vec<Stage<3>>, f64, Vec<Vector<3>>) {
        let mut rnd = Numbers(seed);
        let mut lp = StageLp::<3> {
            horizon,
            a: (0..horizon)
                .map(|_| Matrix::<3>::from_fn(|_, _| rnd.next()))
                .collect(),
            b: (0..horizon)
                .map(|_| Vector::<3>::from_fn(|_, _| rnd.next()))
                .collect(),
            c: vec![Vector::zeros(); horizon],
            coef: Vec::new(),
            single: Vec::new(),
            rhs: Vec::new(),
            weight: Vec::new(),
            stage_start: vec![0],
            order: Vec::new(),
        };
        for _ in 0..horizon {
            for _ in 0..5 {
                lp.coef.push(Stage {
                    x: Vector::<3>::from_fn(|_, _| rnd.next()),
                    u: rnd.next(),
                });
                lp.single.push(None);
                lp.rhs.push(1.0);
                lp.weight.push(rnd.next().abs());
            }
            lp.stage_start.push(lp.coef.len());
        }
        let sigma: Vec<f64> = (0..lp.coef.len())
            .map(|_| 10f64.powf(3.0 * rnd.next()))
            .collect();
        let mut hess = Hessian::new(horizon);
        hess.assemble(&lp, &sigma);
        let g = (0..horizon)
            .map(|_| Stage {
                x: Vector::from_fn(|_, _| rnd.next()),
                u: rnd.next(),
            })
            .collect();
        let e = (0..horizon)
            .map(|_| Vector::from_fn(|_, _| rnd.next()))
            .collect();
        (lp, hess, g, rnd.next(), e)
    }

    #[test]
    fn the_riccati_step_solves_the_kkt_system() {
        const N: usize = 3;
        for (horizon, seed) in [(4, 1), (7, 2), (12, 3)] {
            let (lp, hess, g, g_t, e) = problem(horizon, seed);
            let mut factor = Factor::new(horizon);
            assert!(factor.factor(&lp, &hess));
            let mut step = Step::new(horizon);
            let rhs = StepRhs { g: &g, g_t, e: &e };
            assert!(factor.solve(&lp, &hess, &rhs, &mut Work::new(horizon), &mut step));
            // The same system, dense: unknowns (μ_0, ζ_1, μ_1, …, μ_{N−1}, t, ν).
            let nv = horizon * (N + 1) - N;
            let dim = nv + 1 + horizon * N;
            let var = |k: usize, j: usize| super::super::stages::variable(k, j, N);
            let mut kkt = DMatrix::<f64>::zeros(dim, dim);
            let mut rhs = DMatrix::<f64>::zeros(dim, 1);
            for k in 0..horizon {
                for i in 0..=N {
                    let Some(gi) = var(k, i) else { continue };
                    for j in 0..=N {
                        let Some(gj) = var(k, j) else { continue };
                        kkt[(gi, gj)] = match (i < N, j < N) {
                            (true, true) => hess.q[k][(i, j)],
                            (true, false) => hess.s[k][i],
                            (false, true) => hess.s[k][j],
                            (false, false) => hess.r[k],
                        };
                    }
                    let h = if i < N { hess.h[k].x[i] } else { hess.h[k].u };
                    kkt[(gi, nv)] = h;
                    kkt[(nv, gi)] = h;
                    rhs[gi] = -(if i < N { g[k].x[i] } else { g[k].u });
                }
                for (i, &offset) in e[k].iter().enumerate() {
                    let row = nv + 1 + k * N + i;
                    let mut put = |col: usize, v: f64| {
                        kkt[(row, col)] = v;
                        kkt[(col, row)] = v;
                    };
                    if let Some(next) = (k + 1 < horizon).then(|| var(k + 1, i)).flatten() {
                        put(next, 1.0);
                    }
                    for j in 0..N {
                        if let Some(col) = var(k, j) {
                            put(col, -lp.a[k][(i, j)]);
                        }
                    }
                    put(var(k, N).unwrap(), -lp.b[k][i]);
                    rhs[row] = offset;
                }
            }
            kkt[(nv, nv)] = hess.h_tt;
            rhs[nv] = g_t;
            let dense = kkt.lu().solve(&rhs).expect("nonsingular");
            let mut worst: f64 = (dense[nv] - step.t).abs();
            for k in 0..horizon {
                for j in 0..=N {
                    if let Some(gj) = var(k, j) {
                        let got = if j < N { step.y[k].x[j] } else { step.y[k].u };
                        worst = worst.max((dense[gj] - got).abs());
                    }
                }
                for i in 0..N {
                    worst = worst.max((dense[nv + 1 + k * N + i] - step.nu[k][i]).abs());
                }
            }
            assert!(
                worst < 1e-8,
                "horizon {horizon}: largest difference {worst:e}"
            );
        }
    }
}
