//! What evoswim gives other programs about a creature: its developed body as a
//! MuJoCo model ([`mjcf`]), and a running world's figures for the page's
//! classroom overlays ([`inspect`]).
pub mod inspect;
pub mod mjcf;
