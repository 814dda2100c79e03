//! Spatial (6D) vectors and inertias for the articulated-body algorithm, after
//! Featherstone, "Rigid Body Dynamics Algorithms" (2008), chapter 2.
//!
//! Everything is in world axes about one reference point O (the root part's centre
//! at the start of a step), so no coordinate transforms are needed between links:
//! a motion vector is `(angular velocity, velocity of the body point at O)`, a force
//! vector `(moment about O, force)`. Plain f32 arithmetic only (no fused multiply-add,
//! no transcendental functions), so a step is bit-identical natively and in wasm.
use glam::{Mat3, Vec3};

/// A spatial vector: motion `(w, v_O)` or force `(n_O, f)`.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Spatial {
    pub ang: Vec3,
    pub lin: Vec3,
}

impl Spatial {
    pub const ZERO: Spatial = Spatial {
        ang: Vec3::ZERO,
        lin: Vec3::ZERO,
    };

    pub fn new(ang: Vec3, lin: Vec3) -> Spatial {
        Spatial { ang, lin }
    }

    /// Motion cross motion: `self x m`.
    pub fn cross_motion(self, m: Spatial) -> Spatial {
        Spatial {
            ang: self.ang.cross(m.ang),
            lin: self.ang.cross(m.lin) + self.lin.cross(m.ang),
        }
    }

    /// Motion cross force: `self x* f`.
    pub fn cross_force(self, f: Spatial) -> Spatial {
        Spatial {
            ang: self.ang.cross(f.ang) + self.lin.cross(f.lin),
            lin: self.ang.cross(f.lin),
        }
    }

    /// The pairing of a motion and a force (power).
    pub fn dot(self, other: Spatial) -> f32 {
        self.ang.dot(other.ang) + self.lin.dot(other.lin)
    }

    pub fn scale(self, k: f32) -> Spatial {
        Spatial {
            ang: self.ang * k,
            lin: self.lin * k,
        }
    }
}

impl std::ops::Add for Spatial {
    type Output = Spatial;
    fn add(self, o: Spatial) -> Spatial {
        Spatial {
            ang: self.ang + o.ang,
            lin: self.lin + o.lin,
        }
    }
}

impl std::ops::Sub for Spatial {
    type Output = Spatial;
    fn sub(self, o: Spatial) -> Spatial {
        Spatial {
            ang: self.ang - o.ang,
            lin: self.lin - o.lin,
        }
    }
}

impl std::ops::AddAssign for Spatial {
    fn add_assign(&mut self, o: Spatial) {
        self.ang += o.ang;
        self.lin += o.lin;
    }
}

/// A symmetric spatial inertia `[[a, b], [b^T, c]]` mapping motion to momentum:
/// `I (w, v) = (a w + b v, b^T w + c v)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Inertia {
    pub a: Mat3,
    pub b: Mat3,
    pub c: Mat3,
}

/// The cross-product matrix: `skew(x) y = x × y`.
pub fn skew(x: Vec3) -> Mat3 {
    Mat3::from_cols(
        Vec3::new(0.0, x.z, -x.y),
        Vec3::new(-x.z, 0.0, x.x),
        Vec3::new(x.y, -x.x, 0.0),
    )
}

/// `x y^T`.
pub fn outer(x: Vec3, y: Vec3) -> Mat3 {
    Mat3::from_cols(x * y.x, x * y.y, x * y.z)
}

impl Inertia {
    /// A rigid body of mass `m` with its centre at `r` from O and rotational inertia
    /// `ic` about its centre (world axes).
    pub fn rigid(m: f32, r: Vec3, ic: Mat3) -> Inertia {
        let rx = skew(r);
        let rr = r.dot(r);
        Inertia {
            a: ic + (Mat3::from_diagonal(Vec3::splat(rr)) - outer(r, r)) * m,
            b: rx * m,
            c: Mat3::from_diagonal(Vec3::splat(m)),
        }
    }

    pub fn apply(&self, m: Spatial) -> Spatial {
        Spatial {
            ang: self.a * m.ang + self.b * m.lin,
            lin: self.b.transpose() * m.ang + self.c * m.lin,
        }
    }

    /// `self - u u^T / d`.
    pub fn minus_outer(&self, u: Spatial, d: f32) -> Inertia {
        let k = 1.0 / d;
        Inertia {
            a: self.a - outer(u.ang, u.ang * k),
            b: self.b - outer(u.ang, u.lin * k),
            c: self.c - outer(u.lin, u.lin * k),
        }
    }

    pub fn add(&mut self, o: &Inertia) {
        self.a += o.a;
        self.b += o.b;
        self.c += o.c;
    }

    /// Solves `self x = f` by blocks (Schur complement of the mass block). `None`
    /// when the inertia is singular or not finite.
    pub fn solve(&self, f: Spatial) -> Option<Spatial> {
        let c_inv = self.c.inverse();
        let bc = self.b * c_inv;
        let schur = self.a - bc * self.b.transpose();
        let s_inv = schur.inverse();
        let ang = s_inv * (f.ang - bc * f.lin);
        let lin = c_inv * (f.lin - self.b.transpose() * ang);
        let x = Spatial { ang, lin };
        (x.ang.is_finite() && x.lin.is_finite()).then_some(x)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: Vec3, b: Vec3) -> bool {
        (a - b).length() < 1e-4 * (1.0 + b.length())
    }

    #[test]
    fn rigid_inertia_gives_the_momentum_of_a_moving_body() {
        let m = 2.0;
        let r = Vec3::new(0.3, -0.2, 0.5);
        let ic = Mat3::from_diagonal(Vec3::new(0.1, 0.2, 0.3));
        let w = Vec3::new(0.4, 1.0, -0.7);
        let v_o = Vec3::new(1.0, 2.0, 3.0);
        let h = Inertia::rigid(m, r, ic).apply(Spatial::new(w, v_o));
        // The centre's velocity is v_O + w x r; momentum m v_c; moment about O is
        // Ic w + r x p.
        let v_c = v_o + w.cross(r);
        assert!(close(h.lin, v_c * m));
        assert!(close(h.ang, ic * w + r.cross(v_c * m)));
    }

    #[test]
    fn solve_inverts_apply() {
        let ic = Mat3::from_diagonal(Vec3::new(0.1, 0.2, 0.3));
        let mut i = Inertia::rigid(2.0, Vec3::new(0.3, -0.2, 0.5), ic);
        i.add(&Inertia::rigid(1.0, Vec3::new(-1.0, 0.4, 0.1), ic));
        let x = Spatial::new(Vec3::new(0.2, -0.3, 0.9), Vec3::new(1.5, 0.1, -2.0));
        let y = i.solve(i.apply(x)).unwrap();
        assert!(close(y.ang, x.ang) && close(y.lin, x.lin), "{y:?} != {x:?}");
    }

    #[test]
    fn cross_products_are_dual() {
        // (v x m) . f = -m . (v x* f)
        let v = Spatial::new(Vec3::new(0.1, 0.7, -0.2), Vec3::new(1.0, -0.5, 0.3));
        let m = Spatial::new(Vec3::new(-0.4, 0.2, 0.8), Vec3::new(0.6, 0.9, -1.1));
        let f = Spatial::new(Vec3::new(0.3, -0.6, 0.2), Vec3::new(-0.7, 0.4, 1.3));
        let lhs = v.cross_motion(m).dot(f);
        let rhs = -m.dot(v.cross_force(f));
        assert!((lhs - rhs).abs() < 1e-5, "{lhs} vs {rhs}");
    }
}
