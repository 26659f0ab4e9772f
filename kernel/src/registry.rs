//! Registries: one declaration per kind of thing chosen by name at run time (kernels, Riemann
//! solvers, schemes, float precisions).
//!
//! [`registry!`](mod@crate::registry) turns one list of `Variant = "name"` lines into the kind
//! enum, its `ALL` and `NAMES` constants, `name()`, `Display`, `FromStr` with an
//! [`UnknownName`] error whose text lists every valid name, and, when the variants name their
//! types, the `Any` enum holding one value of any of them with a dispatch macro. Adding a
//! kernel, solver or scheme is one line there plus its own file.

use core::fmt;

/// A name that no entry of a registry carries.
///
/// ```
/// use gdisph_kernel::kernels::KernelKind;
/// let e = "quintic".parse::<KernelKind>().unwrap_err();
/// assert_eq!(
///     e.to_string(),
///     "unknown kernel 'quintic' (expected cubic-spline, wendland-c2, wendland-c4, wendland-c6, gaussian or quintic-spline)"
/// );
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct UnknownName {
    /// What the registry names (`"kernel"`, `"Riemann solver"`, …).
    pub what: &'static str,
    /// The valid names, in the registry's order (the error text lists them).
    pub expected: &'static [&'static str],
    /// The name given, truncated to [`UnknownName::MAX_GIVEN`] bytes (no allocation).
    given: [u8; UnknownName::MAX_GIVEN],
    given_len: u8,
}

impl UnknownName {
    /// How much of the rejected name the error keeps.
    pub const MAX_GIVEN: usize = 40;

    /// The error for `given` in a registry of `what` with the valid names `expected`.
    pub fn new(what: &'static str, expected: &'static [&'static str], given: &str) -> Self {
        let mut end = given.len().min(Self::MAX_GIVEN);
        while !given.is_char_boundary(end) {
            end -= 1;
        }
        let mut buf = [0u8; Self::MAX_GIVEN];
        buf[..end].copy_from_slice(&given.as_bytes()[..end]);
        Self { what, expected, given: buf, given_len: end as u8 }
    }

    /// The rejected name (possibly truncated).
    pub fn given(&self) -> &str {
        core::str::from_utf8(&self.given[..self.given_len as usize]).unwrap_or("")
    }
}

impl fmt::Display for UnknownName {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "unknown {} '{}' (expected ", self.what, self.given())?;
        let n = self.expected.len();
        for (k, name) in self.expected.iter().enumerate() {
            let sep = match k {
                0 => "",
                _ if k + 1 == n => " or ",
                _ => ", ",
            };
            write!(f, "{sep}{name}")?;
        }
        f.write_str(")")
    }
}

impl core::error::Error for UnknownName {}

/// Declares a registry (see the [module docs](mod@crate::registry)).
///
/// ```text
/// registry! {
///     /// docs of the kind enum
///     pub enum SolverKind: "Riemann solver" {
///         /// docs of a variant
///         Exact = "exact" => Exact<T>,
///         …
///     }
///     /// docs of the Any enum
///     any AnySolver<T: Real> dispatch dispatch_solver with $;
/// }
/// ```
///
/// The kind enum gets `ALL`, `NAMES`, `WHAT`, `name()`, `Display` and `FromStr`. With the
/// `any` line (and `=> Type` after each name) it also declares `enum AnySolver<T> {
/// Exact(Exact<T>), … }` with `AnySolver::kind`, and a module-local macro
/// `dispatch_solver!(value, |s| body)` that runs `body` with `s` bound to the concrete value
/// (`with $` hands the macro its own `$`, the stable way to declare a macro from a macro).
#[macro_export]
macro_rules! registry {
    (@count) => { 0usize };
    (@count $head:ident $($tail:ident)*) => { 1usize + $crate::registry!(@count $($tail)*) };
    (
        $(#[$meta:meta])*
        $vis:vis enum $Kind:ident : $what:literal {
            $( $(#[$vmeta:meta])* $Variant:ident = $name:literal => $Ty:ty ),+ $(,)?
        }
        $(#[$anymeta:meta])*
        any $Any:ident < $($gen:ident : $bound:path),* > dispatch $dispatch:ident with $d:tt ;
    ) => {
        $crate::registry! {
            $(#[$meta])*
            $vis enum $Kind : $what {
                $( $(#[$vmeta])* $Variant = $name ),+
            }
        }

        $(#[$anymeta])*
        #[derive(Clone, Copy, Debug, PartialEq)]
        $vis enum $Any<$($gen : $bound),*> {
            $(
                #[doc = concat!("`", $name, "`: [`", stringify!($Ty), "`].")]
                $Variant($Ty)
            ),+
        }

        impl<$($gen : $bound),*> $Any<$($gen),*> {
            /// Which entry of the registry this is.
            pub fn kind(&self) -> $Kind {
                match self {
                    $($Any::$Variant(_) => $Kind::$Variant),+
                }
            }

            /// The entry's name.
            pub fn name(&self) -> &'static str {
                self.kind().name()
            }
        }

        /// Runs `body` with the name bound to the concrete value held (one `match`: a
        /// loop-invariant choice is a perfectly predicted branch).
        #[allow(unused_macros)]
        macro_rules! $dispatch {
            ($d value:expr, |$d s:ident| $d body:expr) => {
                match $d value {
                    $($Any::$Variant($d s) => $d body,)+
                }
            };
        }
    };
    (
        $(#[$meta:meta])*
        $vis:vis enum $Kind:ident : $what:literal {
            $( $(#[$vmeta:meta])* $Variant:ident = $name:literal ),+ $(,)?
        }
    ) => {
        $(#[$meta])*
        #[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
        $vis enum $Kind {
            $( $(#[$vmeta])* $Variant ),+
        }

        impl $Kind {
            /// Every entry, in the order the command line lists them.
            pub const ALL: [$Kind; $crate::registry!(@count $($Variant)+)] = [$($Kind::$Variant),+];
            /// Every entry's name, in the order of [`ALL`](Self::ALL).
            pub const NAMES: &'static [&'static str] = &[$($name),+];
            /// What the registry names, for messages.
            pub const WHAT: &'static str = $what;

            /// The name the command line, snapshots and reports use.
            pub const fn name(self) -> &'static str {
                match self {
                    $($Kind::$Variant => $name),+
                }
            }
        }

        impl ::core::fmt::Display for $Kind {
            fn fmt(&self, f: &mut ::core::fmt::Formatter<'_>) -> ::core::fmt::Result {
                f.write_str(self.name())
            }
        }

        impl ::core::str::FromStr for $Kind {
            type Err = $crate::registry::UnknownName;
            fn from_str(s: &str) -> Result<Self, Self::Err> {
                match s {
                    $($name => Ok($Kind::$Variant),)+
                    _ => Err($crate::registry::UnknownName::new($what, Self::NAMES, s)),
                }
            }
        }
    };
}
