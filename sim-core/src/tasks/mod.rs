//! What a creature is asked to do, and how it is scored: swim straight
//! ([`swim`], with equation 10's [`fitness`]) or follow a [`path`] with its
//! brain ([`follow`], equation 11).
pub mod fitness;
pub mod follow;
pub mod path;
pub mod swim;
