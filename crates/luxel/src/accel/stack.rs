//! The traversal stack: a fixed-size array that is not initialised when a
//! query starts (a deep tree's bound is several kilobytes, which zeroing
//! would cost every ray), with the one unsafe read in one place.

use std::mem::MaybeUninit;

/// At most `N` deferred entries.
pub struct Stack<T: Copy, const N: usize> {
    items: [MaybeUninit<T>; N],
    len: usize,
}

impl<T: Copy, const N: usize> Default for Stack<T, N> {
    #[inline(always)]
    fn default() -> Self {
        Self::new()
    }
}

impl<T: Copy, const N: usize> Stack<T, N> {
    /// An empty stack.
    #[inline(always)]
    #[must_use]
    pub fn new() -> Self {
        Self { items: [const { MaybeUninit::uninit() }; N], len: 0 }
    }

    /// The number of entries.
    #[inline(always)]
    #[must_use]
    pub fn len(&self) -> usize {
        self.len
    }

    /// Empties the stack.
    #[inline(always)]
    pub fn clear(&mut self) {
        self.len = 0;
    }

    /// Pushes `v` (the build bounds the depth, so `N` is never exceeded;
    /// the index is checked all the same).
    #[inline(always)]
    pub fn push(&mut self, v: T) {
        self.items[self.len] = MaybeUninit::new(v);
        self.len += 1;
    }

    #[inline(always)]
    #[allow(unsafe_code)]
    fn get(&self, i: usize) -> T {
        debug_assert!(i < self.len);
        // SAFETY: entries below `len` were written by `push` or `insert`.
        unsafe { self.items[i].assume_init() }
    }

    /// Pops the top entry.
    #[inline(always)]
    pub fn pop(&mut self) -> Option<T> {
        if self.len == 0 {
            return None;
        }
        let top = self.get(self.len - 1);
        self.len -= 1;
        Some(top)
    }

    /// Pushes `v` into the entries from `floor` up, which are kept so that
    /// `below(lower, upper)` holds between neighbours (an insertion sort of
    /// a node's few children).
    #[inline(always)]
    pub fn insert(&mut self, floor: usize, v: T, below: impl Fn(&T, &T) -> bool) {
        let mut j = self.len;
        while j > floor {
            let prev = self.get(j - 1);
            if below(&prev, &v) {
                break;
            }
            self.items[j] = MaybeUninit::new(prev);
            j -= 1;
        }
        self.items[j] = MaybeUninit::new(v);
        self.len += 1;
    }
}
