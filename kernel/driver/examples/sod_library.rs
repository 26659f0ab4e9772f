//! Sod's shock tube with GDISPH through the driver as a library, checked against the exact
//! solution — the same run as `gdisph run sod --scheme gdisph --n 400`, written out so that a
//! code linking `gdisph-driver` sees each piece: the problem's initial conditions, a kernel and
//! a scheme from `gdisph-kernel`, the [`Simulation`] (time bins, neighbour search, h solve) and
//! the exact Riemann solution the run is measured against.
//!
//! ```sh
//! cargo run --release -p gdisph-driver --example sod_library
//! ```
//!
//! It prints the L1 error of the density over |x| < 0.4 (the checker's region for Sod; the
//! tube is periodic with a mirrored interface at x = ±1) and the conserved totals.

use gdisph_driver::problems::{LatticeKind, Problem, ShockTube};
use gdisph_driver::{RunConfig, Simulation};
use gdisph_kernel::IdealGas;
use gdisph_kernel::kernels::CubicSpline;
use gdisph_kernel::riemann::{Exact, Pvrs, RiemannSolver, Side, State, sample};
use gdisph_kernel::schemes::{Gdisph, Reconstruction};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let tube = ShockTube::sod();
    let config = RunConfig::default();
    // 400 equal-mass particles per unit length on the left (50 on the right), h = η × spacing.
    let ic =
        Problem::ShockTube(tube).initial_conditions::<f64, 1>(400, LatticeKind::EqualMass, config.smoothing.eta)?;
    let gas = IdealGas::new(ic.gamma)?;
    // The command line's defaults: PVRS and second-order (limited, reconstructed) Riemann states.
    let scheme = Gdisph { reconstruction: Reconstruction::SECOND_ORDER, ..Gdisph::new(gas, Pvrs) };
    let mut sim = Simulation::new(CubicSpline, scheme, ic.domain, ic.particles, ic.ids, 0.0, tube.t_end, config)?;
    let before = sim.totals_at(0.0);
    sim.advance_to(tube.t_end, |_| {})?;
    let state = sim.state_at(tube.t_end);
    let after = sim.totals_at(tube.t_end);

    // The exact solution at ξ = (x − x0)/t.
    let [rho_l, u_l, p_l] = tube.left;
    let [rho_r, u_r, p_r] = tube.right;
    let left = State::new(&gas, Side::Left, rho_l, u_l, p_l)?;
    let right = State::new(&gas, Side::Right, rho_r, u_r, p_r)?;
    let star = Exact::default().solve(&gas, &left, &right)?;
    let (mut sum, mut count) = (0.0, 0usize);
    for (p, d) in state.particles.iter().zip(&state.derived) {
        let x = p.position[0] - tube.x0;
        if x.abs() < 0.4 {
            let exact = sample(&gas, &left, &right, &star, x / tube.t_end).rho;
            // The kernel mass density Σ_j m_j W_ij, the density the checker compares.
            sum += (d.mass_density - exact).abs();
            count += 1;
        }
    }
    let counters = sim.counters();
    println!(
        "Sod, GDISPH, {} particles: {} events, {} particle updates",
        sim.len(),
        counters.steps,
        counters.particle_updates
    );
    println!("L1(rho) over |x| < 0.4: {:.3e} ({count} particles)", sum / count as f64);
    println!(
        "energy {:.12} -> {:.12} (relative change {:+.1e}), momentum {:+.1e} -> {:+.1e}",
        before.energy(),
        after.energy(),
        (after.energy() - before.energy()) / before.energy(),
        before.momentum[0],
        after.momentum[0]
    );
    Ok(())
}
