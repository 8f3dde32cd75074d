//! Files the core writes itself: every write is atomic ([`atomic`]), and the committed studies
//! carry the digest of the sources that compute them ([`digest`]).

pub mod atomic;
pub mod digest;
