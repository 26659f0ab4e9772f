//! What a problem hands to the generic initial-condition builder: a box, lattice sites, and the
//! flow state at each site.

use super::Site;

/// The velocity and pressure of the initial flow at a position.
pub type StateAt<const D: usize> = Box<dyn Fn(&[f64; D]) -> ([f64; D], f64)>;

/// A problem's initial layout in D dimensions.
pub struct Layout<const D: usize> {
    /// The periodic box's lower corner.
    pub lo: [f64; D],
    /// The box's edge lengths.
    pub size: [f64; D],
    /// The particles' sites (position, mass, spacing); the density is mass / spacing^D.
    pub sites: Vec<Site<D>>,
    /// The velocity and pressure at a site.
    pub state: StateAt<D>,
}
