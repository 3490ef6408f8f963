//! The forwarding impls of the extension traits, generated in one place.

/// Implements `$Trait<T>` for `&P` and `Box<P>` (any `P: $Trait<T> + ?Sized`), each listed
/// method forwarding to the pointee, so that a reference or a `Box<dyn …>` keeps every
/// override. List every method of the trait, defaulted ones too: one left out would fall back
/// to its default behind a pointer (the `testing` checks compare boxed with direct for every
/// method, over every implementation in the crate).
macro_rules! forward_to_pointee {
    ($Trait:ident { $(fn $method:ident(&self $(, $arg:ident: $ty:ty)* $(,)?) -> $ret:ty;)* }) => {
        impl<T: num_traits::Float, P: $Trait<T> + ?Sized> $Trait<T> for &P {
            $(
                #[inline]
                fn $method(&self $(, $arg: $ty)*) -> $ret {
                    (**self).$method($($arg),*)
                }
            )*
        }

        impl<T: num_traits::Float, P: $Trait<T> + ?Sized> $Trait<T> for Box<P> {
            $(
                #[inline]
                fn $method(&self $(, $arg: $ty)*) -> $ret {
                    (**self).$method($($arg),*)
                }
            )*
        }
    };
}

pub(crate) use forward_to_pointee;
