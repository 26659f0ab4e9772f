//! Turning a prepared scheme's run-time choices (the GDISPH solver) into a concrete type once for
//! a whole pass.

use super::object::Prepared;
use gdisph_kernel::Real;
use gdisph_kernel::riemann::AnySolver;
use gdisph_kernel::schemes::{Disph, Gdisph, Scheme, Ssph};

/// A computation to run with a prepared scheme of a concrete type (see [`Concrete`]).
pub(super) trait SchemeVisitor<T: Real, const D: usize> {
    /// What it returns.
    type Output;
    /// Runs it with `scheme`.
    fn visit<S: Scheme<T, D>>(self, scheme: &Prepared<S>) -> Self::Output;
}

/// A prepared scheme whose run-time choices (the GDISPH solver) can be turned into a concrete
/// type once for a whole pass, so that the pair loop is monomorphised like a Rust caller's.
pub(super) trait Concrete<T: Real, const D: usize> {
    /// Runs `visitor` with the scheme as a concrete type.
    fn concrete<V: SchemeVisitor<T, D>>(&self, visitor: V) -> V::Output;
}

impl<T: Real, const D: usize> Concrete<T, D> for Prepared<Ssph<T>> {
    #[inline(always)]
    fn concrete<V: SchemeVisitor<T, D>>(&self, visitor: V) -> V::Output {
        visitor.visit(self)
    }
}

impl<T: Real, const D: usize> Concrete<T, D> for Prepared<Disph<T>> {
    #[inline(always)]
    fn concrete<V: SchemeVisitor<T, D>>(&self, visitor: V) -> V::Output {
        visitor.visit(self)
    }
}

impl<T: Real, const D: usize> Concrete<T, D> for Prepared<Gdisph<T, AnySolver<T>>> {
    #[inline(always)]
    fn concrete<V: SchemeVisitor<T, D>>(&self, visitor: V) -> V::Output {
        let g = &self.scheme;
        macro_rules! with {
            ($solver:expr) => {
                visitor.visit(&Prepared {
                    scheme: Gdisph {
                        gas: g.gas,
                        solver: $solver,
                        switch: g.switch,
                        reconstruction: g.reconstruction,
                        share: g.share,
                    },
                    kernel: self.kernel,
                })
            };
        }
        match g.solver {
            AnySolver::Exact(s) => with!(s),
            AnySolver::Hll(s) => with!(s),
            AnySolver::Hllc(s) => with!(s),
            AnySolver::Pvrs(s) => with!(s),
            AnySolver::Trrs(s) => with!(s),
            AnySolver::Tsrs(s) => with!(s),
            AnySolver::Anrs(s) => with!(s),
        }
    }
}
