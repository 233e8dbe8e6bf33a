//! Streams of many rays ([`Accel::closest_stream`], [`Accel::any_stream`]):
//! a path tracer's bounces and shadow rays, traced several at a time with
//! their traversals interleaved.
//!
//! A lone incoherent ray waits on memory at nearly every step: the next
//! node or leaf block is rarely in cache, and everything after depends on
//! it. A stream keeps [`INTERLEAVE`] traversals in flight and steps them in
//! turn, one node or one leaf block a step; each step ends by prefetching
//! what its ray visits next, so that load overlaps the other rays' steps.
//! Where the rays find their nodes in cache anyway (coherent rays, or a
//! tree that fits in cache), interleaving only costs: the caller says how
//! a stream is traced ([`Traversal`]; the wavefront driver chooses by
//! timing both). Each traversal visits the nodes and leaves of the
//! single-ray query in the same order (a node's leaves nearest first, then
//! its interior children nearest first), so a stream returns exactly the
//! single-ray hits either way.

use super::node8::{BoxRay, BoxTest};
use super::{below, reach, Accel, Found, Nearest, Prepared, Prim, Stack, LEAF, STACK};
use crate::math::Ray;

/// Traversals in flight.
pub const INTERLEAVE: usize = 8;

/// How a stream's rays are traced; both give the same answers.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Traversal {
    /// [`INTERLEAVE`] traversals in flight, stepped in turn.
    Interleaved,
    /// One ray after the other.
    OneByOne,
}

/// A closest-hit traversal in flight: ray `at` of the stream and the node
/// or leaf it visits next (prefetched); its deferred entries are in the
/// stack of its slot.
struct Closest<'a, B> {
    at: usize,
    r: Prepared<'a, B>,
    near: Nearest,
    next: u32,
}

/// An any-hit traversal in flight, and the first primitive it found.
struct Any<'a, B> {
    at: usize,
    r: Prepared<'a, B>,
    range: (f64, f64),
    next: u32,
    found: Option<Prim>,
}

impl Accel {
    /// The nearest hit of each ray `rays[i]` within `(t_min, t_max[i])`,
    /// into `out[i]`: the same as [`Accel::closest`] on each, traced as
    /// `how` says. `object(i, o, t_max)` tests object `o` against ray `i`
    /// of the stream.
    #[allow(unsafe_code)]
    pub fn closest_stream(&self, rays: &[Ray], t_min: f64, t_max: &[f64], how: Traversal, mut object: impl FnMut(usize, u32, f64) -> Option<f64>, out: &mut [Option<Found>]) {
        assert!(rays.len() == out.len() && rays.len() == t_max.len(), "one bound and one result a ray");
        #[cfg(target_arch = "x86_64")]
        if self.build.avx2() {
            // SAFETY: the AVX2 build is chosen only where the processor has AVX2 and FMA.
            return unsafe { self.closest_stream_avx2(rays, t_min, t_max, how, &mut object, out) };
        }
        self.closest_interleaved::<BoxRay>(rays, t_min, t_max, how, &mut object, out);
    }

    /// Whether anything lies along each ray `rays[i]` within
    /// `(t_min, t_max[i])`, and the first primitive found: the same as
    /// [`Accel::any`] on each, traced as `how` says.
    #[allow(unsafe_code)]
    pub fn any_stream(&self, rays: &[Ray], t_min: f64, t_max: &[f64], how: Traversal, mut object: impl FnMut(usize, u32, f64) -> bool, out: &mut [Option<Prim>]) {
        assert!(rays.len() == out.len() && rays.len() == t_max.len(), "one bound and one result a ray");
        #[cfg(target_arch = "x86_64")]
        if self.build.avx2() {
            // SAFETY: as in `closest_stream`.
            return unsafe { self.any_stream_avx2(rays, t_min, t_max, how, &mut object, out) };
        }
        self.any_interleaved::<BoxRay>(rays, t_min, t_max, how, &mut object, out);
    }

    /// [`Self::closest_stream`] compiled for AVX2 and FMA.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma")]
    fn closest_stream_avx2(&self, rays: &[Ray], t_min: f64, t_max: &[f64], how: Traversal, object: &mut impl FnMut(usize, u32, f64) -> Option<f64>, out: &mut [Option<Found>]) {
        self.closest_interleaved::<super::node8::BoxRayAvx2>(rays, t_min, t_max, how, object, out);
    }

    /// [`Self::any_stream`] compiled for AVX2 and FMA.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma")]
    fn any_stream_avx2(&self, rays: &[Ray], t_min: f64, t_max: &[f64], how: Traversal, object: &mut impl FnMut(usize, u32, f64) -> bool, out: &mut [Option<Prim>]) {
        self.any_interleaved::<super::node8::BoxRayAvx2>(rays, t_min, t_max, how, object, out);
    }

    #[inline(always)]
    fn closest_interleaved<B: BoxTest>(&self, rays: &[Ray], t_min: f64, t_max: &[f64], how: Traversal, object: &mut impl FnMut(usize, u32, f64) -> Option<f64>, out: &mut [Option<Found>]) {
        if self.nodes.is_empty() || how == Traversal::OneByOne {
            for (at, (r, o)) in rays.iter().zip(out.iter_mut()).enumerate() {
                *o = self.closest_in::<B>(r, t_min, t_max[at], |i, t| object(at, i, t));
            }
            return;
        }
        interleave(
            rays.len(),
            object,
            |at| Closest { at, r: Prepared::<B>::new(&rays[at]), near: Nearest::new(t_min, t_max[at]), next: 0 },
            |object, q, stack: &mut Stack<(u32, f32), STACK>| self.step_closest(q, stack, object),
            |object, q| {
                let at = q.at;
                let found = self.finish(q.near, &q.r.tri, t_max[at], || self.traverse_closest(&q.r, t_min, t_max[at], &mut |i, t| object(at, i, t), true));
                out[at] = self.unbounded_closest(found, rays[at].from, t_max[at], &mut |i, t| object(at, i, t));
            },
        );
    }

    /// Visits `q.next` and picks the next node or leaf, prefetching it;
    /// `false` when nothing is left within reach.
    #[inline(always)]
    fn step_closest<B: BoxTest>(&self, q: &mut Closest<'_, B>, stack: &mut Stack<(u32, f32), STACK>, object: &mut impl FnMut(usize, u32, f64) -> Option<f64>) -> bool {
        let (c, at) = (q.next, q.at);
        if c & LEAF != 0 {
            q.near.leaf::<B::Leaf>(self, c, &q.r.tri, &mut |i, t| object(at, i, t), false);
        } else {
            let n = &self.nodes[c as usize];
            let (mask, enter) = q.r.boxes.enter(n, q.near.lo, q.near.prune);
            let leaves = mask & n.leaf_mask();
            // Interior children below the leaves, each group far to near;
            // at equal distances the interior children pop the last slot
            // first and the leaves the first slot first, as the single-ray
            // query takes them.
            for (group, leaf) in [(mask & !leaves, false), (leaves, true)] {
                let floor = stack.len();
                let mut m = group;
                while m != 0 {
                    let k = m.trailing_zeros() as usize;
                    m &= m - 1;
                    stack.insert(floor, (n.child[k], B::dist(&enter, k)), |lower, upper| lower.1 > upper.1 || (!leaf && lower.1 == upper.1));
                }
            }
        }
        while let Some((c, t)) = stack.pop() {
            if t <= q.near.prune {
                q.next = c;
                self.prefetch(c);
                return true;
            }
        }
        false
    }

    #[inline(always)]
    fn any_interleaved<B: BoxTest>(&self, rays: &[Ray], t_min: f64, t_max: &[f64], how: Traversal, object: &mut impl FnMut(usize, u32, f64) -> bool, out: &mut [Option<Prim>]) {
        if self.nodes.is_empty() || how == Traversal::OneByOne {
            for (at, (r, o)) in rays.iter().zip(out.iter_mut()).enumerate() {
                *o = self.any_in::<B>(r, t_min, t_max[at], |i, t| object(at, i, t));
            }
            return;
        }
        interleave(
            rays.len(),
            object,
            |at| Any { at, r: Prepared::<B>::new(&rays[at]), range: (t_min, t_max[at]), next: 0, found: None },
            |object, q, stack: &mut Stack<u32, STACK>| self.step_any(q, stack, object),
            |object, q| {
                let at = q.at;
                out[at] = q.found.or_else(|| self.unbounded_any(rays[at].from, t_max[at], &mut |i, t| object(at, i, t)));
            },
        );
    }

    /// Visits `q.next` and picks the next node or leaf, prefetching it;
    /// `false` when the traversal is over (`q.found` the first primitive
    /// found in the tree, if any).
    #[inline(always)]
    fn step_any<B: BoxTest>(&self, q: &mut Any<'_, B>, stack: &mut Stack<u32, STACK>, object: &mut impl FnMut(usize, u32, f64) -> bool) -> bool {
        let (c, at) = (q.next, q.at);
        let (lo, hi) = (below(q.range.0), reach(q.range.1));
        if c & LEAF != 0 {
            q.found = self.leaf_any::<B::Leaf>(c, &q.r.tri, q.range, (lo, hi), &mut |i, t| object(at, i, t));
            if q.found.is_some() {
                // Over: the slot's next traversal starts from an empty stack.
                stack.clear();
                return false;
            }
        } else {
            let n = &self.nodes[c as usize];
            let (mask, _) = q.r.boxes.enter(n, lo, hi);
            let leaves = mask & n.leaf_mask();
            let mut inner = mask & !leaves;
            while inner != 0 {
                stack.push(n.child[inner.trailing_zeros() as usize]);
                inner &= inner - 1;
            }
            // The leaves on top, the lowest slot first, as the single-ray
            // query tests them.
            let mut m = leaves;
            while m != 0 {
                let k = 31 - m.leading_zeros();
                m &= !(1 << k);
                stack.push(n.child[k as usize]);
            }
        }
        let Some(c) = stack.pop() else { return false };
        q.next = c;
        self.prefetch(c);
        true
    }

    /// [`Self::prefetch`] of the children of `n` in `mask`: their loads,
    /// cache misses on a large scene, then overlap one another and the
    /// tests of the leaves before them.
    #[inline(always)]
    pub(super) fn prefetch_children(&self, n: &super::node8::Node8, mut mask: u32) {
        while mask != 0 {
            self.prefetch(n.child[mask.trailing_zeros() as usize]);
            mask &= mask - 1;
        }
    }

    /// Asks for node or leaf block `c` to be brought into cache (a hint:
    /// nothing is read, and no address is ever out of bounds).
    #[inline(always)]
    #[allow(unsafe_code)]
    pub(super) fn prefetch(&self, c: u32) {
        #[cfg(target_arch = "x86_64")]
        {
            use super::{node8::Node8, tri4::Tri4, INDEX, OBJECT};
            use std::arch::x86_64::{_mm_prefetch, _MM_HINT_T0};
            let (p, len): (*const i8, usize) = if c & LEAF == 0 {
                (self.nodes.as_ptr().wrapping_add(c as usize).cast(), size_of::<Node8>())
            } else if c & OBJECT == 0 {
                (self.tris.as_ptr().wrapping_add((c & INDEX) as usize).cast(), size_of::<Tri4>())
            } else {
                return;
            };
            let mut off = 0;
            while off < len {
                // SAFETY: a prefetch reads nothing and cannot fault.
                unsafe { _mm_prefetch::<_MM_HINT_T0>(p.wrapping_add(off)) };
                off += 64;
            }
            // SAFETY: as above; the last line, where the block straddles one more.
            unsafe { _mm_prefetch::<_MM_HINT_T0>(p.wrapping_add(len - 1)) };
        }
        #[cfg(not(target_arch = "x86_64"))]
        let _ = c;
    }
}

/// Runs traversals `0..n`, [`INTERLEAVE`] in flight, one step of each in
/// turn: `start(i)` begins traversal `i`, `step(state, q, stack)` takes
/// one step (`false` once it is over) and `finish(state, q)` answers it.
/// `state` is what the steps and the answers share (the caller's object test).
#[inline(always)]
fn interleave<C, Q, S: Default>(n: usize, state: &mut C, start: impl Fn(usize) -> Q, mut step: impl FnMut(&mut C, &mut Q, &mut S) -> bool, mut finish: impl FnMut(&mut C, Q)) {
    let mut flight: [(Option<Q>, S); INTERLEAVE] = std::array::from_fn(|_| (None, S::default()));
    let mut started = 0;
    loop {
        let mut live = false;
        for (slot, stack) in &mut flight {
            if slot.is_none() && started < n {
                *slot = Some(start(started));
                started += 1;
            }
            let Some(q) = slot else { continue };
            live = true;
            if !step(state, q, stack) {
                if let Some(q) = slot.take() {
                    finish(state, q);
                }
            }
        }
        if !live {
            return;
        }
    }
}

