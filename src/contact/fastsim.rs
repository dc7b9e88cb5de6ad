//! Kalker's simplified theory of rolling contact, FASTSIM (Kalker 1982, "A fast algorithm for
//! the simplified theory of rolling contact", Vehicle System Dynamics 11; SPEC §3.3).
//!
//! The surface displacement is taken proportional to the local traction, `u = L·p`, with three
//! flexibilities fitted to Kalker's linear theory: `L1 = 8a/(3·C11·G)`, `L2 = 8a/(3·C22·G)`,
//! `L3 = π·a·√(a/b)/(4·C23·G)`. Material flows through the ellipse from the leading edge
//! x = +a_j of each lateral strip toward x = −a_j; in adhesion the traction grows as
//! `p_x(x) = −(a_j − x)(ξ/L1 − φy/L3)`, `p_y(x) = −(a_j − x)η/L2 − (a_j² − x²)φ/(2L3)`, which the
//! strip integration reproduces exactly between nodes. Where |p| would exceed the bound
//! `μ·p_n(x, y)`, `p_n = p0·√(1 − x²/a² − y²/b²)`, the element slides: the traction is set to the
//! bound along the trial traction (opposite to the slip).
//!
//! **Slip and dissipation consistent with the tractions (SPEC §3.3, work identity).** The three
//! flexibilities are kept for the tractions: they make the creep forces exact in Kalker's linear
//! limit for ξ, η and φ at once, which no single flexibility can. But they admit no single
//! displacement field under spin (the spin terms use L3 in both components), so no local slip
//! `s = w − ∂u/∂x` derived from them satisfies the energy balance — CONTACT's own FASTSIM
//! dissipates 25.1 N against 21.9 N of creep-force work at φ = 0.5 /m — and the single
//! creepage-weighted flexibility applied to the slip alone (this module's earlier choice)
//! inflated the work 25–60 % with combined creepage or spin, growing with the grid. So the slip
//! work is taken from the energy balance itself, strip by strip: in steady rolling the work done
//! on strip j per metre rolled, `D_j = −∫ p·w dx` with the rigid slip `w = (ξ − φy, η + φx)`,
//! is dissipated in that strip (the elastic term `∫ p·∂u/∂x dx = [½L|p|²]` vanishes because
//! the traction is zero at both edges). Summed over the strips this is exactly
//! `−(Fx·ξ + Fy·η + Mz·φ)` on the grid's own forces. Where the strip dissipates follows
//! FASTSIM's slip map: each sliding cell takes a share proportional to its slip power from the
//! step, `s = L_w·(p − p_trial)/h` (h the step; L_w Kalker's creepage-weighted flexibility
//! `(|ξ|L1 + |η|L2 + c|φ|L3)/√(ξ² + η² + c²φ²)`, so full slip returns the rigid slip), and the
//! trailing cell also takes the release of its remaining traction, `½·L_w·|p_last|²` per unit
//! width: the traction must fall to zero at the trailing edge, inside the cell, by slip. A
//! small slip zone that no cell resolves is therefore not lost (its work sits on the trailing
//! cell), and the patch's wear does not jump when a cell tips into slip (its share starts at
//! zero). The scaled slips are what [`FastsimWorkspace::slip_x`] / `slip_y` return;
//! `Σ |p|·|s|·A` ([`FastsimWorkspace::friction_work_n`]) is the strip balance summed (strips
//! whose balance comes out negative under strong spin are clamped to zero work).
//!
//! Grid: `ny` strips of equal width `2b/ny` across the lateral direction and `nx` cells of equal
//! length `2a_j/nx` along each strip; tractions, pressure and slip are evaluated at cell centres
//! (midpoint rule: exact for the linear adhesion profile along x; across strips the relative
//! error on the linear-theory force is exactly `1/(2·ny²)`). The discrete pressure is scaled so
//! that `Σ p_e·A_e = N` exactly (the midpoint rule alone misses the square-root edge by
//! O(n^{-3/2})), which makes the full-slip force μN exact.
//!
//! Element `e = j·nx + i` is strip j (y increasing) and cell i counted from the leading edge.
//!
//! Sign convention: forces and tractions act ON THE WHEEL in the contact frame (x rolling, y
//! lateral in the contact plane, z the normal into the wheel), Kalker's signs: positive
//! creepage gives negative force (`Fx ≈ −G c² C11 ξ` for small ξ); `Mz = Σ (x·t_y − y·t_x)·A`
//! about the normal through the ellipse centre. Slip components have the creepage sign
//! (wheel relative to rail, / V). No allocation per call.

use super::creepage::Creepages;
use super::error::{ContactError, finite};
use super::hertz::HertzPatch;
use super::kalker::kalker_coefficients;
use super::material::Material;
use std::ops::Range;

/// Largest cell count per direction accepted by [`FastsimWorkspace::new`].
pub const MAX_GRID: usize = 2000;

/// Tangential force resultants on the wheel (contact frame, Kalker's signs).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Forces {
    /// Longitudinal force Fx (N).
    pub fx_n: f64,
    /// Lateral force Fy in the contact plane (N).
    pub fy_n: f64,
    /// Spin moment Mz about the contact normal (N·m).
    pub mz_nm: f64,
}

/// Preallocated per-element results of [`fastsim`]; element `e = j·nx + i` (module doc).
#[derive(Debug, Clone)]
pub struct FastsimWorkspace {
    nx: usize,
    ny: usize,
    x_m: Vec<f64>,
    y_m: Vec<f64>,
    dx_m: Vec<f64>,
    area_m2: Vec<f64>,
    pressure_pa: Vec<f64>,
    tx_pa: Vec<f64>,
    ty_pa: Vec<f64>,
    slip_x: Vec<f64>,
    slip_y: Vec<f64>,
    sliding: Vec<bool>,
    /// Per strip: the first element that dissipates (its first sliding cell, or the trailing
    /// cell when only the edge release dissipates; the row's end when none does).
    first_dissipating: Vec<usize>,
    /// The grid on the unit circle (a = b = 1), computed once by [`Self::stretched`] (empty
    /// otherwise): cell centres x̂ per element, strip centres ŷ and cell lengths dx̂ per strip,
    /// and the pressure p̂ per element
    /// normalised so that Σ p̂·dx̂·dŷ = 1. A patch's grid is this one scaled: x = a·x̂,
    /// y = b·ŷ, dx = a·dx̂, p = N/(a·b)·p̂ (the ellipse is the unit circle stretched).
    unit_x: Vec<f64>,
    unit_y: Vec<f64>,
    unit_dx: Vec<f64>,
    unit_p: Vec<f64>,
    /// Whether a patch's grid is the unit grid stretched ([`Self::stretched`]) or computed on
    /// the ellipse itself ([`Self::new`]); the two agree to rounding.
    stretched: bool,
    a_m: f64,
    b_m: f64,
    /// Bit patterns of (a, b, p0, N) of the patch whose grid and normalised pressure the
    /// arrays hold: a call on the same patch (the creep table fills many creepages on one
    /// patch) skips recomputing them — the same values, not an approximation.
    patch_key: Option<[u64; 4]>,
}

impl FastsimWorkspace {
    /// As [`Self::new`], but each patch's grid is the unit circle's grid (computed here, once)
    /// stretched to the ellipse: no square root per element, the same grid to rounding (last
    /// bits). For the wear stage, which solves a new patch on every sample. The dynamics keep
    /// [`Self::new`]: their creep-table nodes (cached on disk, spot-checked bit for bit) and the
    /// chaotic worn-profile regressions of issue 19 (`tests/longterm_worn_lift.rs` flips on a
    /// last-bit change of these nodes) stay as they were.
    pub fn stretched(nx: usize, ny: usize) -> Result<Self, ContactError> {
        let mut ws = Self::new(nx, ny)?;
        (ws.unit_x, ws.unit_y, ws.unit_dx, ws.unit_p) = unit_grid(nx, ny);
        ws.stretched = true;
        Ok(ws)
    }

    /// Workspace for `nx` cells along the rolling direction × `ny` lateral strips (1..=MAX_GRID).
    pub fn new(nx: usize, ny: usize) -> Result<Self, ContactError> {
        if nx == 0 || ny == 0 || nx > MAX_GRID || ny > MAX_GRID {
            return Err(ContactError::InvalidGrid {
                nx,
                ny,
                max: MAX_GRID,
            });
        }
        let n = nx * ny;
        Ok(Self {
            nx,
            ny,
            first_dissipating: vec![0; ny],
            unit_x: Vec::new(),
            unit_y: Vec::new(),
            unit_dx: Vec::new(),
            unit_p: Vec::new(),
            stretched: false,
            x_m: vec![0.0; n],
            y_m: vec![0.0; n],
            dx_m: vec![0.0; ny],
            area_m2: vec![0.0; n],
            pressure_pa: vec![0.0; n],
            tx_pa: vec![0.0; n],
            ty_pa: vec![0.0; n],
            slip_x: vec![0.0; n],
            slip_y: vec![0.0; n],
            sliding: vec![false; n],
            a_m: 0.0,
            b_m: 0.0,
            patch_key: None,
        })
    }
    /// Cells per strip (rolling direction).
    pub fn nx(&self) -> usize {
        self.nx
    }
    /// Number of lateral strips.
    pub fn ny(&self) -> usize {
        self.ny
    }
    /// Number of elements nx·ny.
    pub fn len(&self) -> usize {
        self.nx * self.ny
    }
    /// Always false (a workspace has at least one element).
    pub fn is_empty(&self) -> bool {
        false
    }
    /// Element index of cell `i` (from the leading edge) in strip `j`.
    pub fn index(&self, j: usize, i: usize) -> usize {
        j * self.nx + i
    }
    /// Element centres along the rolling direction x (m, patch frame, + leading edge).
    pub fn x_m(&self) -> &[f64] {
        &self.x_m
    }
    /// Element centres across, y lateral in the contact plane (m).
    pub fn y_m(&self) -> &[f64] {
        &self.y_m
    }
    /// Cell length along x in each strip (m), per strip j.
    pub fn dx_m(&self) -> &[f64] {
        &self.dx_m
    }
    /// Strip width 2b/ny (m).
    pub fn dy_m(&self) -> f64 {
        2.0 * self.b_m / self.ny as f64
    }
    /// Semi-axes (a, b) of the last solved patch (m).
    pub fn semi_axes_m(&self) -> (f64, f64) {
        (self.a_m, self.b_m)
    }
    /// Element areas (m²).
    pub fn area_m2(&self) -> &[f64] {
        &self.area_m2
    }
    /// Normal pressure at element centres (Pa), normalised so Σ p·A = N.
    pub fn pressure_pa(&self) -> &[f64] {
        &self.pressure_pa
    }
    /// Longitudinal traction on the wheel (Pa).
    pub fn tx_pa(&self) -> &[f64] {
        &self.tx_pa
    }
    /// Lateral traction on the wheel (Pa).
    pub fn ty_pa(&self) -> &[f64] {
        &self.ty_pa
    }
    /// Longitudinal local slip (slip velocity / V): nonzero on the sliding cells and on each
    /// strip's trailing cell (its edge release, module doc), 0 elsewhere.
    pub fn slip_x(&self) -> &[f64] {
        &self.slip_x
    }
    /// Lateral local slip (slip velocity / V), nonzero where [`Self::slip_x`] is.
    pub fn slip_y(&self) -> &[f64] {
        &self.slip_y
    }
    /// Sliding flag per element: FASTSIM's slip/adhesion map (the traction at the bound).
    pub fn sliding(&self) -> &[bool] {
        &self.sliding
    }
    /// Whether element e dissipates (nonzero slip): the sliding cells and the trailing cells
    /// that release their strip's remaining traction.
    pub fn dissipates(&self, e: usize) -> bool {
        self.slip_x[e] != 0.0 || self.slip_y[e] != 0.0
    }
    /// The elements of strip j from its first dissipating one to its trailing cell: every
    /// element of the strip outside this range is in adhesion (zero slip), so a sum over the
    /// dissipating elements may skip it.
    pub fn dissipating_cells(&self, j: usize) -> Range<usize> {
        self.first_dissipating[j]..(j + 1) * self.nx
    }
    /// Magnitude of the local slip of element e (dimensionless).
    pub fn slip(&self, e: usize) -> f64 {
        self.slip_x[e].hypot(self.slip_y[e])
    }
    /// Magnitude of the traction of element e (Pa).
    pub fn traction_pa(&self, e: usize) -> f64 {
        self.tx_pa[e].hypot(self.ty_pa[e])
    }
    /// Fraction of the contact area that slides.
    pub fn slip_area_fraction(&self) -> f64 {
        let total: f64 = self.area_m2.iter().sum();
        if total <= 0.0 {
            return 0.0;
        }
        let s: f64 = (0..self.len())
            .filter(|&e| self.sliding[e])
            .map(|e| self.area_m2[e])
            .sum();
        s / total
    }
    /// Frictional work per metre rolled, Σ |t|·|s|·A (N, i.e. W per m/s of V), ≥ 0: the
    /// strips' energy balance, `−(Fx·ξ + Fy·η + Mz·φ)` on this grid (module doc).
    pub fn friction_work_n(&self) -> f64 {
        (0..self.len())
            .map(|e| {
                -(self.tx_pa[e] * self.slip_x[e] + self.ty_pa[e] * self.slip_y[e]) * self.area_m2[e]
            })
            .sum()
    }
    fn clear(&mut self) {
        for v in [
            &mut self.x_m,
            &mut self.y_m,
            &mut self.area_m2,
            &mut self.pressure_pa,
            &mut self.tx_pa,
            &mut self.ty_pa,
            &mut self.slip_x,
            &mut self.slip_y,
        ] {
            v.fill(0.0);
        }
        self.dx_m.fill(0.0);
        self.sliding.fill(false);
        for (j, f) in self.first_dissipating.iter_mut().enumerate() {
            *f = (j + 1) * self.nx;
        }
        self.a_m = 0.0;
        self.patch_key = None;
        self.b_m = 0.0;
    }
}

pub(crate) fn check_patch(patch: &HertzPatch) -> Result<(), ContactError> {
    let bad = || ContactError::InvalidPatch {
        a_m: patch.a_m,
        b_m: patch.b_m,
        p0_pa: patch.p0_pa,
        load_n: patch.normal_load_n,
    };
    for v in [patch.a_m, patch.b_m, patch.p0_pa, patch.normal_load_n] {
        if !v.is_finite() || v < 0.0 {
            return Err(bad());
        }
    }
    let zero = patch.normal_load_n == 0.0;
    if !zero && (patch.a_m <= 0.0 || patch.b_m <= 0.0 || patch.p0_pa <= 0.0) {
        return Err(bad());
    }
    Ok(())
}

pub(crate) fn check_mu(mu: f64) -> Result<(), ContactError> {
    if mu.is_finite() && mu > 0.0 {
        Ok(())
    } else {
        Err(ContactError::InvalidFriction { mu })
    }
}

/// FASTSIM on the workspace's grid (module doc). An unloaded patch (N = 0) gives zero forces.
pub fn fastsim(
    patch: &HertzPatch,
    creep: &Creepages,
    mu: f64,
    mat: &Material,
    ws: &mut FastsimWorkspace,
) -> Result<Forces, ContactError> {
    check_patch(patch)?;
    check_mu(mu)?;
    creep.validate()?;
    mat.validate()?;
    if patch.normal_load_n == 0.0 {
        ws.clear();
        return Ok(Forces::default());
    }
    let (a, b) = (patch.a_m, patch.b_m);
    let (nx, ny) = (ws.nx, ws.ny);
    let g = mat.shear_modulus_pa();
    let k = kalker_coefficients(a / b, mat.poisson_ratio);
    let l1 = 8.0 * a / (3.0 * k.c11 * g);
    let l2 = 8.0 * a / (3.0 * k.c22 * g);
    let l3 = std::f64::consts::PI * a * (a / b).sqrt() / (4.0 * k.c23 * g);
    let c = (a * b).sqrt();
    let (xi, eta, phi) = (creep.xi, creep.eta, creep.phi_per_m);
    let norm = (xi * xi + eta * eta + c * c * phi * phi).sqrt();
    let lw = if norm > 0.0 {
        (xi.abs() * l1 + eta.abs() * l2 + c * phi.abs() * l3) / norm
    } else {
        l1
    };
    ws.a_m = a;
    ws.b_m = b;
    let dy = 2.0 * b / ny as f64;
    let key = [a, b, patch.p0_pa, patch.normal_load_n].map(f64::to_bits);
    if ws.patch_key != Some(key) {
        patch_grid(patch, ws, dy);
        ws.patch_key = Some(key);
    }

    let (inv_l1, inv_l2, half_inv_l3) = (1.0 / l1, 1.0 / l2, 0.5 / l3);
    let mut f = Forces::default();
    for j in 0..ny {
        let row = j * nx..(j + 1) * nx;
        let y = ws.y_m[row.start];
        let dx = ws.dx_m[j];
        let aj = dx * nx as f64 / 2.0;
        let wx = xi * inv_l1 - 2.0 * phi * y * half_inv_l3; // −d p_x/dx in adhesion
        let wy = eta * inv_l2;
        let (mut px, mut py) = (0.0_f64, 0.0_f64);
        let mut x_prev = aj;
        let (mut sx, mut sy, mut sm) = (0.0, 0.0, 0.0);
        // `shape` = Σ −t·s of the sliding cells as FASTSIM's step gives them (per unit area,
        // summed over the strip's cells); `first` the first sliding cell (within the row).
        let mut shape = 0.0;
        let mut first = nx;
        // L_w/h: the first cell's step from the leading edge is half a cell.
        let k_cell = lw / dx;
        let mut k_slip = 2.0 * k_cell;
        // The row's slices, zipped: no bounds check in the element loop (the hot path).
        let cells = ws.pressure_pa[row.clone()]
            .iter()
            .zip(&ws.x_m[row.clone()])
            .zip(
                ws.tx_pa[row.clone()]
                    .iter_mut()
                    .zip(&mut ws.ty_pa[row.clone()]),
            )
            .zip(
                ws.slip_x[row.clone()]
                    .iter_mut()
                    .zip(&mut ws.slip_y[row.clone()]),
            )
            .zip(&mut ws.sliding[row.clone()]);
        for (i, ((((&pn, &x), (t_x, t_y)), (s_x, s_y)), slides)) in cells.enumerate() {
            let h = x_prev - x;
            let tx = px - h * wx;
            let ty = py - h * wy - phi * (x_prev * x_prev - x * x) * half_inv_l3;
            let bound = mu * pn;
            let mag2 = tx * tx + ty * ty;
            if mag2 > bound * bound {
                let f_scale = bound / mag2.sqrt();
                px = tx * f_scale;
                py = ty * f_scale;
                *slides = true;
                let (slx, sly) = (k_slip * (px - tx), k_slip * (py - ty));
                *s_x = slx;
                *s_y = sly;
                shape -= px * slx + py * sly;
                first = first.min(i);
            } else {
                px = tx;
                py = ty;
                *slides = false;
                *s_x = 0.0;
                *s_y = 0.0;
            }
            *t_x = px;
            *t_y = py;
            sx += px;
            sy += py;
            sm += x * py - y * px;
            x_prev = x;
            k_slip = k_cell;
        }
        // Strip energy balance (module doc): −Σ t·w with the rigid slip w = (ξ − φy, η + φx),
        // which is the strip's own −(ξ·Fx + η·Fy + φ·Mz) per unit area.
        let work = -(xi * sx + eta * sy + phi * sm);
        // The trailing cell's traction still has to fall to zero at the edge x = −a_j: its
        // elastic energy ½·L_w·|t|² per unit width is released there by slip.
        let t_last2 = px * px + py * py;
        let release = 0.5 * lw * t_last2 / dx;
        let first = row.start + first;
        distribute_strip_work(ws, first..row.end, work.max(0.0), shape, release, t_last2);
        ws.first_dissipating[j] = if release > 0.0 {
            first.min(row.end - 1)
        } else {
            first
        };
        let da = dx * dy;
        f.fx_n += sx * da;
        f.fy_n += sy * da;
        f.mz_nm += sm * da;
    }
    finite("FASTSIM force Fx", f.fx_n)?;
    finite("FASTSIM force Fy", f.fy_n)?;
    finite("FASTSIM moment Mz", f.mz_nm)?;
    Ok(f)
}

/// Scales a strip's slips so that its frictional power Σ −t·s equals its energy balance
/// `work` (both per unit area, summed over the strip's cells; module doc). `cells` runs from
/// the strip's first sliding cell to its end (the trailing cell). The shape is FASTSIM's own:
/// each sliding cell keeps its share of the strip's slip power `shape`, and the trailing cell
/// also takes the edge release `release` along −t (its traction, of squared magnitude
/// `t_last2`). Without any weight (all tractions zero) there is nothing to dissipate.
fn distribute_strip_work(
    ws: &mut FastsimWorkspace,
    cells: Range<usize>,
    work: f64,
    shape: f64,
    release: f64,
    t_last2: f64,
) {
    let weights = shape + release;
    if weights <= 0.0 {
        return;
    }
    let scale = work / weights;
    let last = cells.end - 1;
    let (sl, sx, sy) = (
        &ws.sliding[cells.clone()],
        &mut ws.slip_x[cells.clone()],
        &mut ws.slip_y[cells],
    );
    for ((&s, x), y) in sl.iter().zip(sx.iter_mut()).zip(sy.iter_mut()) {
        if s {
            *x *= scale;
            *y *= scale;
        }
    }
    if release > 0.0 {
        let extra = scale * release / t_last2;
        ws.slip_x[last] -= extra * ws.tx_pa[last];
        ws.slip_y[last] -= extra * ws.ty_pa[last];
    }
}

/// The unit-circle grid (a = b = 1) of an nx × ny workspace: cell centres x̂ per element,
/// strip centres ŷ and cell lengths dx̂ per strip, normalised pressure p̂ per element with
/// Σ p̂·dx̂·dŷ = 1 (dŷ = 2/ny) — the midpoint rule on √(1 − x̂² − ŷ²), rescaled (module doc).
fn unit_grid(nx: usize, ny: usize) -> (Vec<f64>, Vec<f64>, Vec<f64>, Vec<f64>) {
    let dy = 2.0 / ny as f64;
    let (mut xs, mut ps) = (vec![0.0; nx * ny], vec![0.0; nx * ny]);
    let (mut ys, mut dxs) = (vec![0.0; ny], vec![0.0; ny]);
    let mut load = 0.0;
    for j in 0..ny {
        let y = -1.0 + (j as f64 + 0.5) * dy;
        let aj = (1.0 - y * y).max(0.0).sqrt();
        let dx = 2.0 * aj / nx as f64;
        (ys[j], dxs[j]) = (y, dx);
        let mut strip = 0.0;
        for i in 0..nx {
            let x = aj - (i as f64 + 0.5) * dx;
            let p = (1.0 - x * x - y * y).max(0.0).sqrt();
            xs[j * nx + i] = x;
            ps[j * nx + i] = p;
            strip += p;
        }
        load += strip * dx * dy;
    }
    ps.iter_mut().for_each(|p| *p /= load);
    (xs, ys, dxs, ps)
}

/// The grid of `patch` (cell centres, strip lengths, areas) and the elliptic pressure at the
/// cell centres normalised so that Σ p·A = N (module doc), into the workspace: for a
/// [`FastsimWorkspace::stretched`] one the unit grid stretched to the ellipse (x = a·x̂,
/// y = b·ŷ, dx = a·dx̂, p = N/(a·b)·p̂), else computed on the ellipse.
fn patch_grid(patch: &HertzPatch, ws: &mut FastsimWorkspace, dy: f64) {
    if !ws.stretched {
        return patch_grid_on_ellipse(patch, ws, dy);
    }
    let (a, b) = (patch.a_m, patch.b_m);
    let nx = ws.nx;
    let p_scale = patch.normal_load_n / (a * b);
    for j in 0..ws.ny {
        let dx = a * ws.unit_dx[j];
        ws.dx_m[j] = dx;
        let y = b * ws.unit_y[j];
        let row = j * nx..(j + 1) * nx;
        let cells = ws.x_m[row.clone()]
            .iter_mut()
            .zip(&mut ws.y_m[row.clone()])
            .zip(
                ws.area_m2[row.clone()]
                    .iter_mut()
                    .zip(&mut ws.pressure_pa[row.clone()]),
            )
            .zip(ws.unit_x[row.clone()].iter().zip(&ws.unit_p[row]));
        for (((x, ye), (area, p)), (&ux, &up)) in cells {
            *x = a * ux;
            *ye = y;
            *area = dx * dy;
            *p = p_scale * up;
        }
    }
}

/// The grid of `patch` computed on the ellipse itself (cell centres, strip lengths, areas, the
/// elliptic pressure at the centres normalised so that Σ p·A = N): [`FastsimWorkspace::new`].
fn patch_grid_on_ellipse(patch: &HertzPatch, ws: &mut FastsimWorkspace, dy: f64) {
    let (a, b) = (patch.a_m, patch.b_m);
    let (nx, ny) = (ws.nx, ws.ny);
    let (inv_a2, inv_b2) = (1.0 / (a * a), 1.0 / (b * b));
    let mut load = 0.0;
    for j in 0..ny {
        let y = -b + (j as f64 + 0.5) * dy;
        let aj = a * (1.0 - y * y * inv_b2).max(0.0).sqrt();
        let dx = 2.0 * aj / nx as f64;
        ws.dx_m[j] = dx;
        let row = j * nx..(j + 1) * nx;
        let (xs, ps) = (&mut ws.x_m[row.clone()], &mut ws.pressure_pa[row.clone()]);
        let (ys, areas) = (&mut ws.y_m[row.clone()], &mut ws.area_m2[row]);
        let mut strip_load = 0.0;
        for i in 0..nx {
            let x = aj - (i as f64 + 0.5) * dx;
            let q = 1.0 - x * x * inv_a2 - y * y * inv_b2;
            let p = patch.p0_pa * q.max(0.0).sqrt();
            xs[i] = x;
            ys[i] = y;
            areas[i] = dx * dy;
            ps[i] = p;
            strip_load += p;
        }
        load += strip_load * dx * dy;
    }
    let scale = if load > 0.0 {
        patch.normal_load_n / load
    } else {
        0.0
    };
    ws.pressure_pa.iter_mut().for_each(|p| *p *= scale);
}

#[cfg(test)]
#[path = "fastsim_tests.rs"]
mod tests;

#[cfg(test)]
#[path = "fastsim_work_tests.rs"]
mod work_tests;
