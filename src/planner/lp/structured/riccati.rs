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

use super::stages::{Matrix, Space, Stage, StageLp, Vector};
use nalgebra::linalg::FullPivLU;
use nalgebra::{DMatrix, DVector, DefaultAllocator, Dim, Dyn};

/// The quadratic part of the step problem: per stage `Q_k`, `s_k`, `r_k` and the coupling
/// `h_k` with `Δt`, and `h_tt`.
#[derive(Debug, Clone)]
pub(super) struct Hessian<D: Dim>
where
    DefaultAllocator: Space<D>,
{
    pub q: Vec<Matrix<D>>,
    pub s: Vec<Vector<D>>,
    pub r: Vec<f64>,
    pub h: Vec<Stage<D>>,
    pub h_tt: f64,
}

impl<D: Dim> Hessian<D>
where
    DefaultAllocator: Space<D>,
{
    /// `Gᵀ diag(σ) G` for the rows `a_rᵀ y_k − w_r t` of `lp`.
    pub fn assemble(&mut self, lp: &StageLp<D>, sigma: &[f64]) {
        let n = lp.n();
        self.h_tt = 0.0;
        for k in 0..lp.horizon {
            let (q, s, h) = (&mut self.q[k], &mut self.s[k], &mut self.h[k]);
            q.fill(0.0);
            s.fill(0.0);
            h.x.fill(0.0);
            h.u = 0.0;
            let mut r = 0.0;
            for row in lp.rows_of(k) {
                let (sg, w, a) = (sigma[row], lp.weight[row], &lp.coef[row]);
                match lp.single[row] {
                    Some(j) if j < n => q[(j, j)] += sg * a.x[j] * a.x[j],
                    Some(_) => r += sg * a.u * a.u,
                    None => {
                        q.ger(sg, &a.x, &a.x, 1.0);
                        s.axpy(a.u * sg, &a.x, 1.0);
                        r += a.u * a.u * sg;
                    }
                }
                h.x.axpy(-sg * w, &a.x, 1.0);
                h.u -= a.u * sg * w;
                self.h_tt += sg * w * w;
            }
            self.r[k] = r;
        }
    }

    /// Zeros for the stages of `lp`.
    pub fn new(lp: &StageLp<D>) -> Self {
        Hessian {
            q: vec![lp.zero_matrix(); lp.horizon],
            s: vec![lp.zero_vector(); lp.horizon],
            r: vec![0.0; lp.horizon],
            h: vec![lp.zero_stage(); lp.horizon],
            h_tt: 0.0,
        }
    }
}

/// The factorization: gains per stage and the `(n+1)×(n+1)` system.
#[derive(Debug, Clone)]
pub(super) struct Factor<D: Dim>
where
    DefaultAllocator: Space<D>,
{
    p_next: Vec<Matrix<D>>,
    gain: Vec<Vector<D>>,
    h_ux: Vec<Vector<D>>,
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
pub(super) struct StepRhs<'a, D: Dim>
where
    DefaultAllocator: Space<D>,
{
    pub g: &'a [Stage<D>],
    pub g_t: f64,
    pub e: &'a [Vector<D>],
}

/// The solution: `y`, `Δt` and the multipliers `ν`.
pub(super) struct Step<D: Dim>
where
    DefaultAllocator: Space<D>,
{
    pub y: Vec<Stage<D>>,
    pub t: f64,
    pub nu: Vec<Vector<D>>,
}

impl<D: Dim> Step<D>
where
    DefaultAllocator: Space<D>,
{
    pub fn new(lp: &StageLp<D>) -> Self {
        Step {
            y: vec![lp.zero_stage(); lp.horizon],
            t: 0.0,
            nu: vec![lp.zero_vector(); lp.horizon],
        }
    }
}

impl<D: Dim> Factor<D>
where
    DefaultAllocator: Space<D>,
{
    pub fn new(lp: &StageLp<D>) -> Self {
        let n = lp.n();
        Factor {
            p_next: vec![lp.zero_matrix(); lp.horizon],
            gain: vec![lp.zero_vector(); lp.horizon],
            h_ux: vec![lp.zero_vector(); lp.horizon],
            h_uu: vec![0.0; lp.horizon],
            schur: DMatrix::zeros(n + 1, n + 1),
            schur_scale: DVector::from_element(n + 1, 1.0),
            schur_lu: None,
        }
    }

    /// The backward sweep for `hess`; `false` if a pivot `H_uu` is not positive.
    pub fn factor(&mut self, lp: &StageLp<D>, hess: &Hessian<D>) -> bool {
        let n = lp.n();
        let mut p = lp.zero_matrix();
        let mut phi = Matrix::<D>::identity_generic(lp.dim, lp.dim);
        let mut p_t = lp.zero_vector();
        let (mut m_rho, mut zn_t, mut hdz_t) = (lp.zero_matrix(), lp.zero_vector(), 0.0);
        for k in (0..lp.horizon).rev() {
            let (a, b) = (&lp.a[k], &lp.b[k]);
            self.p_next[k].copy_from(&p);
            let pb = &p * b;
            let h_uu = hess.r[k] + b.dot(&pb);
            if !(h_uu > 0.0 && h_uu.is_finite()) {
                return false;
            }
            let h_ux = &hess.s[k] + a.tr_mul(&pb);
            let gain = &h_ux * (-1.0 / h_uu);
            let g_u = hess.h[k].u + b.dot(&p_t);
            let kappa_t = -g_u / h_uu;
            let v = phi.tr_mul(b);
            m_rho.ger(-1.0 / h_uu, &v, &v, 1.0);
            zn_t.axpy(kappa_t, &v, 1.0);
            hdz_t -= g_u * g_u / h_uu;
            if k > 0 {
                p_t = &hess.h[k].x + a.tr_mul(&p_t) + &h_ux * kappa_t;
                // Joseph form: a sum of positive semidefinite terms, so rounding cannot make
                // P indefinite when the weights σ span many orders of magnitude.
                let mut stage = hess.q[k].clone();
                stage.ger(1.0, &hess.s[k], &gain, 1.0);
                stage.ger(1.0, &gain, &hess.s[k], 1.0);
                stage.ger(hess.r[k], &gain, &gain, 1.0);
                let next = match &lp.a_pattern {
                    // With `closed = A + b gᵀ`: `P closed = P A + (P b) gᵀ` and
                    // `closedᵀ C = Aᵀ C + g (bᵀ C)`, the products with `A` through its nonzeros
                    // (the same congruence, in O(n²) for a sparse A).
                    Some(pattern) => {
                        let mut c = times_sparse(&p, a, pattern);
                        c.ger(1.0, &pb, &gain, 1.0);
                        let mut next = sparse_tr_times(a, pattern, &c);
                        next.ger(1.0, &gain, &c.tr_mul(b), 1.0);
                        let mut turned = sparse_tr_times(a, pattern, &phi);
                        turned.ger(1.0, &gain, &phi.tr_mul(b), 1.0);
                        phi = turned;
                        stage + next
                    }
                    None => {
                        let mut closed = a.clone();
                        closed.ger(1.0, b, &gain, 1.0);
                        let next = stage + closed.tr_mul(&(&p * &closed));
                        phi = closed.tr_mul(&phi);
                        next
                    }
                };
                p = (&next + next.transpose()) * 0.5;
            }
            self.h_ux[k] = h_ux;
            self.h_uu[k] = h_uu;
            self.gain[k] = gain;
        }
        let schur = &mut self.schur;
        schur[(0, 0)] = hess.h_tt + hdz_t;
        for i in 0..n {
            schur[(0, i + 1)] = zn_t[i];
            schur[(i + 1, 0)] = zn_t[i];
            for j in 0..n {
                schur[(i + 1, j + 1)] = m_rho[(i, j)];
            }
        }
        // A free component of ζ_N has no condition: its row and column are 0 (its rows of
        // A_{N−1}, B_{N−1} are), and the pinned 1 makes its multiplier 0.
        for i in (0..n).filter(|&i| lp.free_at_arrival.contains(i)) {
            schur.row_mut(i + 1).fill(0.0);
            schur.column_mut(i + 1).fill(0.0);
            schur[(i + 1, i + 1)] = 1.0;
        }
        for i in 0..=n {
            let d = schur[(i, i)].abs().sqrt();
            self.schur_scale[i] = if d > 0.0 && d.is_finite() { d } else { 1.0 };
        }
        let d = &self.schur_scale;
        let equilibrated = DMatrix::from_fn(n + 1, n + 1, |i, j| schur[(i, j)] / (d[i] * d[j]));
        self.schur_lu = Some(equilibrated.full_piv_lu());
        true
    }

    /// The backward pass for gradients `g`, offsets `e` and terminal multiplier `rho`:
    /// `κ_k` and `p_{k+1}` for every stage.
    fn backward(
        &self,
        lp: &StageLp<D>,
        g: &[Stage<D>],
        e: &[Vector<D>],
        rho: Vector<D>,
        kappa: &mut [f64],
        p_next: &mut [Vector<D>],
    ) {
        let mut p = rho;
        for k in (0..lp.horizon).rev() {
            let m = &self.p_next[k] * &e[k] + &p;
            let kap = -(g[k].u + lp.b[k].dot(&m)) / self.h_uu[k];
            kappa[k] = kap;
            if k > 0 {
                let next = &g[k].x + lp.a[k].tr_mul(&m) + &self.h_ux[k] * kap;
                p_next[k] = std::mem::replace(&mut p, next);
            } else {
                p_next[k] = p;
                break;
            }
        }
    }

    /// The forward pass without the solution: `hᵀ y` and `ζ_N`.
    fn forward_summary(
        &self,
        lp: &StageLp<D>,
        hess: &Hessian<D>,
        e: &[Vector<D>],
        kappa: &[f64],
    ) -> (f64, Vector<D>) {
        let mut x = lp.zero_vector();
        let mut h_dot = 0.0;
        for k in 0..lp.horizon {
            let u = self.gain[k].dot(&x) + kappa[k];
            h_dot += hess.h[k].x.dot(&x) + hess.h[k].u * u;
            x = &lp.a[k] * &x + &lp.b[k] * u + &e[k];
        }
        (h_dot, x)
    }

    /// The forward pass: fills `step.y` and `step.nu`.
    fn forward(
        &self,
        lp: &StageLp<D>,
        e: &[Vector<D>],
        kappa: &[f64],
        p_next: &[Vector<D>],
        step: &mut Step<D>,
    ) {
        let mut x = lp.zero_vector();
        for k in 0..lp.horizon {
            let u = self.gain[k].dot(&x) + kappa[k];
            let next = &lp.a[k] * &x + &lp.b[k] * u + &e[k];
            step.nu[k] = -(&self.p_next[k] * &next + &p_next[k]);
            step.y[k].x = std::mem::replace(&mut x, next);
            step.y[k].u = u;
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
        lp: &StageLp<D>,
        hess: &Hessian<D>,
        rhs: &StepRhs<D>,
        work: &mut Work<D>,
        step: &mut Step<D>,
    ) -> bool {
        let n = lp.n();
        self.backward(
            lp,
            rhs.g,
            rhs.e,
            lp.zero_vector(),
            &mut work.kappa,
            &mut work.p,
        );
        let (h_dot, zn) = self.forward_summary(lp, hess, rhs.e, &work.kappa);
        let mut b = DVector::zeros(n + 1);
        b[0] = rhs.g_t - h_dot;
        for i in 0..n {
            b[i + 1] = -zn[i];
        }
        let Some(sol) = self.terminal(&b) else {
            return false;
        };
        let dt = sol[0];
        let rho = Vector::<D>::from_fn_generic(lp.dim, nalgebra::U1, |i, _| sol[i + 1]);
        for (k, g) in rhs.g.iter().enumerate() {
            let w = &mut work.g[k];
            w.x.copy_from(&g.x);
            w.x.axpy(dt, &hess.h[k].x, 1.0);
            w.u = g.u + hess.h[k].u * dt;
        }
        self.backward(lp, &work.g, rhs.e, rho, &mut work.kappa, &mut work.p);
        self.forward(lp, rhs.e, &work.kappa, &work.p, step);
        step.t = dt;
        true
    }
}

/// `m A` through the nonzeros `pattern` of `A`.
fn times_sparse<D: Dim>(m: &Matrix<D>, a: &Matrix<D>, pattern: &[(usize, usize)]) -> Matrix<D>
where
    DefaultAllocator: Space<D>,
{
    let (rows, cols) = m.shape_generic();
    let mut out = Matrix::<D>::zeros_generic(rows, cols);
    for &(i, j) in pattern {
        let v = a[(i, j)];
        if v != 0.0 {
            out.column_mut(j).axpy(v, &m.column(i), 1.0);
        }
    }
    out
}

/// `Aᵀ m` through the nonzeros `pattern` of `A`.
fn sparse_tr_times<D: Dim>(a: &Matrix<D>, pattern: &[(usize, usize)], m: &Matrix<D>) -> Matrix<D>
where
    DefaultAllocator: Space<D>,
{
    let (rows, cols) = m.shape_generic();
    let mut out = Matrix::<D>::zeros_generic(rows, cols);
    for &(i, j) in pattern {
        let v = a[(i, j)];
        if v != 0.0 {
            for c in 0..out.ncols() {
                out[(j, c)] += v * m[(i, c)];
            }
        }
    }
    out
}

/// Scratch space for [`Factor::solve`].
pub(super) struct Work<D: Dim>
where
    DefaultAllocator: Space<D>,
{
    kappa: Vec<f64>,
    p: Vec<Vector<D>>,
    g: Vec<Stage<D>>,
}

impl<D: Dim> Work<D>
where
    DefaultAllocator: Space<D>,
{
    pub fn new(lp: &StageLp<D>) -> Self {
        Work {
            kappa: vec![0.0; lp.horizon],
            p: vec![lp.zero_vector(); lp.horizon],
            g: vec![lp.zero_stage(); lp.horizon],
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::crane::layout::Components;
    use nalgebra::{Const, DMatrix, U1};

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

    type Problem<D> = (StageLp<D>, Hessian<D>, Vec<Stage<D>>, f64, Vec<Vector<D>>);

    /// A small random step problem of state dimension `dim`: stage Hessians `Σ σ a aᵀ`
    /// over random rows.
    fn problem<D: Dim>(dim: D, horizon: usize, seed: u64, free: Components) -> Problem<D>
    where
        DefaultAllocator: Space<D>,
    {
        let mut rnd = Numbers(seed);
        let vector = |rnd: &mut Numbers| Vector::<D>::from_fn_generic(dim, U1, |_, _| rnd.next());
        let mut lp = StageLp::<D> {
            dim,
            horizon,
            // Entries of size 1/√n keep the products of the A_k bounded, as a discretized
            // crane's are, so that the dense solve is as exact as the recursion.
            a: (0..horizon)
                .map(|_| {
                    let scale = 1.0 / (dim.value() as f64).sqrt();
                    Matrix::<D>::from_fn_generic(dim, dim, |_, _| rnd.next() * scale)
                })
                .collect(),
            b: (0..horizon).map(|_| vector(&mut rnd)).collect(),
            c: vec![Vector::zeros_generic(dim, U1); horizon],
            coef: Vec::new(),
            single: Vec::new(),
            rhs: Vec::new(),
            weight: Vec::new(),
            stage_start: vec![0],
            order: Vec::new(),
            free_at_arrival: free,
            a_pattern: None,
        };
        // The free components of ζ_N have no rows in the last step (as `StageLp::read` leaves
        // them).
        for i in (0..dim.value()).filter(|&i| free.contains(i)) {
            lp.a[horizon - 1].row_mut(i).fill(0.0);
            lp.b[horizon - 1][i] = 0.0;
        }
        for _ in 0..horizon {
            for _ in 0..5 {
                lp.coef.push(Stage {
                    x: vector(&mut rnd),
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
        let mut hess = Hessian::new(&lp);
        hess.assemble(&lp, &sigma);
        let g = (0..horizon)
            .map(|_| Stage {
                x: vector(&mut rnd),
                u: rnd.next(),
            })
            .collect();
        let mut e: Vec<Vector<D>> = (0..horizon).map(|_| vector(&mut rnd)).collect();
        for i in (0..dim.value()).filter(|&i| free.contains(i)) {
            e[horizon - 1][i] = 0.0;
        }
        (lp, hess, g, rnd.next(), e)
    }

    /// The relative residual of the Riccati step in the dense KKT system of a random problem
    /// of dimension `dim`, and the step (`y`, `t`, `ν`).
    fn kkt_residual<D: Dim>(dim: D, horizon: usize, seed: u64) -> (f64, Vec<f64>)
    where
        DefaultAllocator: Space<D>,
    {
        kkt_residual_free(dim, horizon, seed, Components::none())
    }

    /// [`kkt_residual`] with the components `free` of `ζ_N` free: the dense system has no
    /// rows for them (an identity row keeps its size, and its multiplier must be 0).
    fn kkt_residual_free<D: Dim>(
        dim: D,
        horizon: usize,
        seed: u64,
        free: Components,
    ) -> (f64, Vec<f64>)
    where
        DefaultAllocator: Space<D>,
    {
        let (lp, hess, g, g_t, e) = problem(dim, horizon, seed, free);
        kkt_residual_of(lp, hess, g, g_t, e, free)
    }

    /// The relative KKT residual of the Riccati step for the step problem given.
    fn kkt_residual_of<D: Dim>(
        lp: StageLp<D>,
        hess: Hessian<D>,
        g: Vec<Stage<D>>,
        g_t: f64,
        e: Vec<Vector<D>>,
        free: Components,
    ) -> (f64, Vec<f64>)
    where
        DefaultAllocator: Space<D>,
    {
        let n = lp.n();
        let horizon = lp.horizon;
        let mut factor = Factor::new(&lp);
        assert!(factor.factor(&lp, &hess));
        let mut step = Step::new(&lp);
        let rhs = StepRhs { g: &g, g_t, e: &e };
        assert!(factor.solve(&lp, &hess, &rhs, &mut Work::new(&lp), &mut step));
        // The same system, dense: unknowns (μ_0, ζ_1, μ_1, …, μ_{N−1}, t, ν).
        let nv = horizon * (n + 1) - n;
        let size = nv + 1 + horizon * n;
        let var = |k: usize, j: usize| super::super::stages::variable(k, j, n);
        let mut kkt = DMatrix::<f64>::zeros(size, size);
        let mut rhs = DMatrix::<f64>::zeros(size, 1);
        for k in 0..horizon {
            for i in 0..=n {
                let Some(gi) = var(k, i) else { continue };
                for j in 0..=n {
                    let Some(gj) = var(k, j) else { continue };
                    kkt[(gi, gj)] = match (i < n, j < n) {
                        (true, true) => hess.q[k][(i, j)],
                        (true, false) => hess.s[k][i],
                        (false, true) => hess.s[k][j],
                        (false, false) => hess.r[k],
                    };
                }
                let h = if i < n { hess.h[k].x[i] } else { hess.h[k].u };
                kkt[(gi, nv)] = h;
                kkt[(nv, gi)] = h;
                rhs[gi] = -(if i < n { g[k].x[i] } else { g[k].u });
            }
            for (i, &offset) in e[k].iter().enumerate() {
                let row = nv + 1 + k * n + i;
                if k + 1 == horizon && free.contains(i) {
                    kkt[(row, row)] = 1.0;
                    continue;
                }
                let mut put = |col: usize, v: f64| {
                    kkt[(row, col)] = v;
                    kkt[(col, row)] = v;
                };
                if let Some(next) = (k + 1 < horizon).then(|| var(k + 1, i)).flatten() {
                    put(next, 1.0);
                }
                for j in 0..n {
                    if let Some(col) = var(k, j) {
                        put(col, -lp.a[k][(i, j)]);
                    }
                }
                put(var(k, n).unwrap(), -lp.b[k][i]);
                rhs[row] = offset;
            }
        }
        kkt[(nv, nv)] = hess.h_tt;
        rhs[nv] = g_t;
        // The Riccati step in the dense ordering, and its residual in the dense system:
        // relative to ‖K‖ ‖x‖ + ‖r‖ it is the backward error, small however ill-conditioned
        // the system is.
        let mut x = DMatrix::<f64>::zeros(size, 1);
        for k in 0..horizon {
            for j in 0..=n {
                if let Some(gj) = var(k, j) {
                    x[gj] = if j < n { step.y[k].x[j] } else { step.y[k].u };
                }
            }
            for i in 0..n {
                x[nv + 1 + k * n + i] = step.nu[k][i];
            }
        }
        x[nv] = step.t;
        let residual = (&kkt * &x - &rhs).amax();
        let norm_k = kkt
            .row_iter()
            .map(|r| r.iter().map(|v| v.abs()).sum::<f64>())
            .fold(0.0, f64::max);
        let worst = residual / (norm_k * x.amax() + rhs.amax());
        let mut values = lp.flatten(&step.y);
        values.push(step.t);
        values.extend(step.nu.iter().flat_map(|v| v.iter().copied()));
        (worst, values)
    }

    #[test]
    fn the_riccati_step_solves_the_kkt_system() {
        for (horizon, seed) in [(4, 1), (7, 2), (12, 3)] {
            let (worst, _) = kkt_residual(Const::<3>, horizon, seed);
            assert!(
                worst < 1e-12,
                "horizon {horizon}: relative residual {worst:e}"
            );
        }
    }

    #[test]
    fn the_riccati_step_solves_the_kkt_system_at_any_state_dimension() {
        // The horizon at least the dimension: one input per stage must reach ζ_N = 0.
        for (n, horizon, seed) in [(1, 9, 4), (2, 6, 5), (8, 14, 6), (13, 20, 7)] {
            let (worst, _) = kkt_residual(Dyn(n), horizon, seed);
            assert!(
                worst < 1e-12,
                "n = {n}, horizon {horizon}: relative residual {worst:e}"
            );
        }
    }

    #[test]
    fn the_riccati_step_solves_the_kkt_system_with_a_partly_free_terminal_state() {
        // A robust LP's ζ_N: the drive and the nominal block held, the other blocks free;
        // with a velocity target the position free too.
        let blocks = |r: std::ops::Range<usize>| Components::range(r);
        for (n, free, horizon, seed) in [
            (6, blocks(4..6), 8, 9),
            (9, blocks(4..8), 12, 10),
            (5, blocks(2..4), 6, 11),
            (6, blocks(0..1), 8, 12),
            (9, blocks(4..8).with(0), 12, 13),
        ] {
            let (worst, values) = kkt_residual_free(Dyn(n), horizon, seed, free);
            assert!(
                worst < 1e-12,
                "n = {n}, free {free:?}: relative residual {worst:e}"
            );
            // ν_{N−1} of a free component is 0.
            let nu_last = &values[values.len() - n..];
            assert!(
                (0..n)
                    .filter(|&i| free.contains(i))
                    .all(|i| nu_last[i] == 0.0),
                "{nu_last:?}"
            );
        }
    }

    #[test]
    fn the_sparse_products_give_the_dense_step() {
        // A robust LP's A: a drive block and uncoupled 2×2 blocks (about 2 nonzeros per
        // column), at n = 10 with the last 4 components free; the step through the nonzeros
        // equals the dense one and solves the KKT system.
        let (n, horizon, free) = (10, 14, Components::range(6..10));
        let (mut lp, hess, g, g_t, e) = problem(Dyn(n), horizon, 12, free);
        for (k, a) in lp.a.iter_mut().enumerate() {
            let keep = |i: usize, j: usize| i == j || (i / 2 == j / 2) || (i == 0 && j == 1);
            for i in 0..n {
                for j in 0..n {
                    if !keep(i, j) || (k + 1 == horizon && free.contains(i)) {
                        a[(i, j)] = 0.0;
                    }
                }
            }
        }
        let dense = kkt_residual_of(lp.clone(), hess.clone(), g.clone(), g_t, e.clone(), free);
        lp.a_pattern = super::super::stages::sparse_pattern(&lp.a, n);
        assert!(lp.a_pattern.is_some());
        let sparse = kkt_residual_of(lp, hess, g, g_t, e, free);
        assert!(sparse.0 < 1e-12, "relative residual {:e}", sparse.0);
        assert!(dense.0 < 1e-12, "relative residual {:e}", dense.0);
        let worst = dense
            .1
            .iter()
            .zip(&sparse.1)
            .map(|(d, s)| (d - s).abs() / d.abs().max(1.0))
            .fold(0.0, f64::max);
        // Both are backward stable; they differ by what the system's conditioning makes of
        // rounding (a random sparse A steers the state poorly: 2e-6 here).
        assert!(worst < 1e-5, "largest relative difference {worst:e}");
    }

    #[test]
    fn the_fixed_and_the_dynamic_kernels_give_the_same_step() {
        // Same numbers (the generator is seeded), two storage types, one algorithm.
        let (_, fixed) = kkt_residual(Const::<5>, 9, 8);
        let (_, dynamic) = kkt_residual(Dyn(5), 9, 8);
        assert_eq!(fixed.len(), dynamic.len());
        let worst = fixed
            .iter()
            .zip(&dynamic)
            .map(|(f, d)| (f - d).abs() / f.abs().max(1.0))
            .fold(0.0, f64::max);
        assert!(worst < 1e-12, "largest relative difference {worst:e}");
    }
}
