//! Spatial algebra over any [`Real`], written out entry by entry so that a recorded
//! trace keeps only the operations on entries that are not constant zeros and ones.
//!
//! Conventions as [`crate::spatial`]: a motion m = (ω, v) and a force f = (n, f),
//! angular part first, at the origin of the frame they are written in. A [`Frame`]
//! is the pose (R, p) of a child frame in its parent (x_parent = R x_child + p).
//! A spatial inertia is stored as its three 3 × 3 blocks `[A B; Bᵀ C]`, A and C
//! symmetric (6 entries each), about the frame's origin.

use super::real::Real;
use crate::spatial::{Joint, JointKind, Pose, RigidInertia};

/// A 3-vector.
pub(super) type V3<S> = [S; 3];
/// A 3 × 3 matrix, by rows.
pub(super) type M3<S> = [[S; 3]; 3];
/// A spatial vector (angular part first).
pub(super) type V6<S> = [S; 6];

/// Constants of the scalar type: `k(c)` is the number c.
pub(super) type Constant<'a, S> = &'a dyn Fn(f64) -> S;

/// How close (absolute) a constant rotation entry must be to 0 or ±1 to be taken
/// as exactly that: 1e-15, about 4.5 ulp of 1.
pub(super) const SNAP: f64 = 1e-15;

/// The pose (R, p) of a child frame in its parent.
#[derive(Clone, Copy)]
pub(super) struct Frame<S> {
    pub(super) r: M3<S>,
    pub(super) p: V3<S>,
}

pub(super) fn cross<S: Real>(a: &V3<S>, b: &V3<S>) -> V3<S> {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

fn add3<S: Real>(a: &V3<S>, b: &V3<S>) -> V3<S> {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}

/// R x.
fn mul<S: Real>(r: &M3<S>, x: &V3<S>) -> V3<S> {
    [0, 1, 2].map(|i| r[i][0] * x[0] + r[i][1] * x[1] + r[i][2] * x[2])
}

/// Rᵀ x.
fn mul_t<S: Real>(r: &M3<S>, x: &V3<S>) -> V3<S> {
    [0, 1, 2].map(|i| r[0][i] * x[0] + r[1][i] * x[1] + r[2][i] * x[2])
}

pub(super) fn angular<S: Copy>(m: &V6<S>) -> V3<S> {
    [m[0], m[1], m[2]]
}

pub(super) fn linear<S: Copy>(m: &V6<S>) -> V3<S> {
    [m[3], m[4], m[5]]
}

pub(super) fn spatial<S: Copy>(a: &V3<S>, l: &V3<S>) -> V6<S> {
    [a[0], a[1], a[2], l[0], l[1], l[2]]
}

pub(super) fn add6<S: Real>(a: &V6<S>, b: &V6<S>) -> V6<S> {
    [0, 1, 2, 3, 4, 5].map(|i| a[i] + b[i])
}

pub(super) fn dot6<S: Real>(a: &V6<S>, b: &V6<S>) -> S {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3] + a[4] * b[4] + a[5] * b[5]
}

pub(super) fn scale6<S: Real>(a: &V6<S>, s: S) -> V6<S> {
    a.map(|x| x * s)
}

impl<S: Real> Frame<S> {
    /// The constant pose `pose`. A rotation entry within [`SNAP`] of 0, 1 or −1 is
    /// taken as that number: rpy angles of ±π/2 in f64 give entries of 6.1e-17 where
    /// the rotation has zeros, and folding them to exact zeros and ones turns the
    /// rotation into a signed permutation, whose products cost nothing. The rotation
    /// moves by less than 1e-15, below the rounding of the algorithms' sums.
    pub(super) fn constant(pose: &Pose, k: Constant<'_, S>) -> Self {
        let snap = |x: f64| {
            [0.0, 1.0, -1.0]
                .into_iter()
                .find(|c| (x - c).abs() <= SNAP)
                .unwrap_or(x)
        };
        Frame {
            r: [0, 1, 2].map(|i| [0, 1, 2].map(|j| k(snap(pose.rotation[(i, j)])))),
            p: [0, 1, 2].map(|i| k(pose.translation[i])),
        }
    }

    /// The pose of the body frame in the joint frame at joint position `q`: a
    /// rotation R = c 1 + s a× + (1 − c) a aᵀ about the unit axis a (exact 0 and 1
    /// where a is a coordinate axis), or a translation q a.
    pub(super) fn joint(joint: &Joint, q: S, k: Constant<'_, S>) -> Self {
        let identity: M3<S> = [0, 1, 2].map(|i| [0, 1, 2].map(|j| k(f64::from(i == j))));
        match joint.kind {
            JointKind::Revolute(a) => {
                let (s, c) = q.sin_cos();
                let t = k(1.0) - c;
                let along = a.iter().position(|x| x.abs() == 1.0);
                let ax = [k(a[0]), k(a[1]), k(a[2])];
                let skew = [
                    [k(0.0), -ax[2], ax[1]],
                    [ax[2], k(0.0), -ax[0]],
                    [-ax[1], ax[0], k(0.0)],
                ];
                let mut r = identity;
                for i in 0..3 {
                    for j in 0..3 {
                        r[i][j] = if along == Some(i) && i == j {
                            k(1.0)
                        } else if along.is_some() {
                            // a aᵀ is zero off the axis' own entry.
                            c * identity[i][j] + s * skew[i][j]
                        } else {
                            c * identity[i][j] + s * skew[i][j] + t * (ax[i] * ax[j])
                        };
                    }
                }
                Frame {
                    r,
                    p: [k(0.0), k(0.0), k(0.0)],
                }
            }
            JointKind::Prismatic(a) => Frame {
                r: identity,
                p: [k(a[0]) * q, k(a[1]) * q, k(a[2]) * q],
            },
            JointKind::Fixed => Frame {
                r: identity,
                p: [k(0.0), k(0.0), k(0.0)],
            },
        }
    }

    /// A parent-frame motion in the child frame: ω_c = Rᵀω, v_c = Rᵀ(v − p × ω).
    pub(super) fn motion_to_child(&self, m: &V6<S>) -> V6<S> {
        let w = angular(m);
        let pw = cross(&self.p, &w);
        let v = linear(m);
        let v = [v[0] - pw[0], v[1] - pw[1], v[2] - pw[2]];
        spatial(&mul_t(&self.r, &w), &mul_t(&self.r, &v))
    }

    /// A child-frame force in the parent frame: f_p = R f, n_p = R n + p × f_p.
    pub(super) fn force_to_parent(&self, f: &V6<S>) -> V6<S> {
        let fp = mul(&self.r, &linear(f));
        let n = add3(&mul(&self.r, &angular(f)), &cross(&self.p, &fp));
        spatial(&n, &fp)
    }

    /// The child-frame inertia `i` seen in the parent frame, Xᵀ I X: the blocks
    /// rotated (R A Rᵀ, R B Rᵀ, R C Rᵀ) and moved to the parent's origin with P = p×:
    /// A ← A + P Bᵀ + (P Bᵀ)ᵀ − P C P, B ← B + P C, C unchanged.
    pub(super) fn inertia_to_parent(&self, i: &Inertia<S>) -> Inertia<S> {
        let r = &self.r;
        let rotate_sym = |s: &Sym3<S>| -> Sym3<S> {
            let full = s.full();
            // T = R S, then T Rᵀ (upper triangle).
            let t: M3<S> = [0, 1, 2].map(|a| {
                [0, 1, 2]
                    .map(|b| r[a][0] * full[0][b] + r[a][1] * full[1][b] + r[a][2] * full[2][b])
            });
            Sym3::from_fn(|a, b| t[a][0] * r[b][0] + t[a][1] * r[b][1] + t[a][2] * r[b][2])
        };
        let a = rotate_sym(&i.a);
        let c = rotate_sym(&i.c);
        let rb: M3<S> = [0, 1, 2].map(|x| {
            [0, 1, 2].map(|y| r[x][0] * i.b[0][y] + r[x][1] * i.b[1][y] + r[x][2] * i.b[2][y])
        });
        let b: M3<S> = [0, 1, 2].map(|x| {
            [0, 1, 2].map(|y| rb[x][0] * r[y][0] + rb[x][1] * r[y][1] + rb[x][2] * r[y][2])
        });
        let p = &self.p;
        // P X for the skew P of p: row x of P is (p × ·) applied to the columns.
        let skew_mul = |m: &M3<S>| -> M3<S> {
            let col = |y: usize| cross(p, &[m[0][y], m[1][y], m[2][y]]);
            let cols = [col(0), col(1), col(2)];
            [0, 1, 2].map(|x| [0, 1, 2].map(|y| cols[y][x]))
        };
        let bt: M3<S> = [0, 1, 2].map(|x| [0, 1, 2].map(|y| b[y][x]));
        let pbt = skew_mul(&bt);
        let cfull = c.full();
        let pc = skew_mul(&cfull);
        // P C P = −(P C)(p×)ᵀ... computed as P (C P) with C P = −(P C)ᵀ.
        let cp: M3<S> = [0, 1, 2].map(|x| [0, 1, 2].map(|y| -pc[y][x]));
        let pcp = skew_mul(&cp);
        let a_new = Sym3::from_fn(|x, y| a.get(x, y) + pbt[x][y] + pbt[y][x] - pcp[x][y]);
        let b_new: M3<S> = [0, 1, 2].map(|x| [0, 1, 2].map(|y| b[x][y] + pc[x][y]));
        Inertia {
            a: a_new,
            b: b_new,
            c,
        }
    }
}

/// A symmetric 3 × 3 matrix: (xx, xy, xz, yy, yz, zz).
#[derive(Clone, Copy)]
pub(super) struct Sym3<S>(pub(super) [S; 6]);

const SYM: [[usize; 3]; 3] = [[0, 1, 2], [1, 3, 4], [2, 4, 5]];

impl<S: Real> Sym3<S> {
    fn from_fn(f: impl Fn(usize, usize) -> S) -> Self {
        Sym3([f(0, 0), f(0, 1), f(0, 2), f(1, 1), f(1, 2), f(2, 2)])
    }

    fn get(&self, i: usize, j: usize) -> S {
        self.0[SYM[i][j]]
    }

    fn full(&self) -> M3<S> {
        [0, 1, 2].map(|i| [0, 1, 2].map(|j| self.get(i, j)))
    }

    fn mul(&self, x: &V3<S>) -> V3<S> {
        mul(&self.full(), x)
    }
}

/// A spatial inertia `[A B; Bᵀ C]` about a frame's origin.
#[derive(Clone, Copy)]
pub(super) struct Inertia<S> {
    pub(super) a: Sym3<S>,
    pub(super) b: M3<S>,
    pub(super) c: Sym3<S>,
}

impl<S: Real> Inertia<S> {
    /// The constant inertia of `body`: A = I_c + m c× c×ᵀ, B = m c×, C = m 1.
    pub(super) fn constant(body: &RigidInertia, k: Constant<'_, S>) -> Self {
        let m6 = body.matrix();
        Inertia {
            a: Sym3::from_fn(|i, j| k(m6[(i, j)])),
            b: [0, 1, 2].map(|i| [0, 1, 2].map(|j| k(m6[(i, j + 3)]))),
            c: Sym3::from_fn(|i, j| k(m6[(i + 3, j + 3)])),
        }
    }

    /// I m: (A ω + B v, Bᵀ ω + C v).
    pub(super) fn apply(&self, m: &V6<S>) -> V6<S> {
        let (w, v) = (angular(m), linear(m));
        let n = add3(&self.a.mul(&w), &mul(&self.b, &v));
        let f = add3(&mul_t(&self.b, &w), &self.c.mul(&v));
        spatial(&n, &f)
    }

    /// Entry (i, j) of the 6 × 6 matrix, i ≤ j.
    fn upper(&self, i: usize, j: usize) -> S {
        match (i < 3, j < 3) {
            (true, true) => self.a.get(i, j),
            (true, false) => self.b[i][j - 3],
            _ => self.c.get(i - 3, j - 3),
        }
    }

    /// I − u uᵀ s (a rank-one update; s a scalar, 1/D in the ABA).
    pub(super) fn minus_outer(&self, u: &V6<S>, s: S) -> Self {
        let us = scale6(u, s);
        Inertia {
            a: Sym3::from_fn(|i, j| self.upper(i, j) - us[i] * u[j]),
            b: [0, 1, 2].map(|i| [0, 1, 2].map(|j| self.upper(i, j + 3) - us[i] * u[j + 3])),
            c: Sym3::from_fn(|i, j| self.upper(i + 3, j + 3) - us[i + 3] * u[j + 3]),
        }
    }

    /// The sum of two inertias in the same frame.
    pub(super) fn plus(&self, o: &Self) -> Self {
        Inertia {
            a: Sym3::from_fn(|i, j| self.a.get(i, j) + o.a.get(i, j)),
            b: [0, 1, 2].map(|i| [0, 1, 2].map(|j| self.b[i][j] + o.b[i][j])),
            c: Sym3::from_fn(|i, j| self.c.get(i, j) + o.c.get(i, j)),
        }
    }
}

/// m₁ × m₂ (motion cross product): (ω₁ × ω₂, ω₁ × v₂ + v₁ × ω₂).
pub(super) fn cross_motion<S: Real>(a: &V6<S>, b: &V6<S>) -> V6<S> {
    let (w, v) = (angular(a), linear(a));
    let (w2, v2) = (angular(b), linear(b));
    spatial(&cross(&w, &w2), &add3(&cross(&w, &v2), &cross(&v, &w2)))
}

/// m ×* f (force cross product): (ω × n + v × f, ω × f).
pub(super) fn cross_force<S: Real>(m: &V6<S>, f: &V6<S>) -> V6<S> {
    let (w, v) = (angular(m), linear(m));
    let (n, fl) = (angular(f), linear(f));
    spatial(&add3(&cross(&w, &n), &cross(&v, &fl)), &cross(&w, &fl))
}

/// S, the joint's motion subspace, as constants.
pub(super) fn subspace<S: Real>(joint: &Joint, k: Constant<'_, S>) -> V6<S> {
    let s = joint.motion_subspace();
    [0, 1, 2, 3, 4, 5].map(|i| k(s[i]))
}

/// The pose of body `i` in its parent at the coordinate `q`: the joint's origin
/// (constant), then the joint.
pub(super) struct ParentPose<S> {
    pub(super) origin: Frame<S>,
    pub(super) joint: Frame<S>,
}

impl<S: Real> ParentPose<S> {
    pub(super) fn motion_to_child(&self, m: &V6<S>) -> V6<S> {
        self.joint.motion_to_child(&self.origin.motion_to_child(m))
    }

    pub(super) fn force_to_parent(&self, f: &V6<S>) -> V6<S> {
        self.origin.force_to_parent(&self.joint.force_to_parent(f))
    }

    pub(super) fn inertia_to_parent(&self, i: &Inertia<S>) -> Inertia<S> {
        self.origin
            .inertia_to_parent(&self.joint.inertia_to_parent(i))
    }
}
