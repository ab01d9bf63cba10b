//! Disjoint sets (union–find) over indices 0..n, with path halving. The
//! smaller root always wins a union, so the sets' roots do not depend on
//! the order of the unions (the results built on them stay the same bits
//! whatever the thread count or input order).

/// Union–find over indices.
pub(crate) struct Sets(Vec<usize>);

impl Sets {
    /// `n` singletons.
    pub(crate) fn new(n: usize) -> Sets {
        Sets((0..n).collect())
    }

    /// The root of `i`'s set: its smallest member.
    pub(crate) fn find(&mut self, mut i: usize) -> usize {
        while self.0[i] != i {
            self.0[i] = self.0[self.0[i]];
            i = self.0[i];
        }
        i
    }

    /// Joins the sets of `a` and `b`.
    pub(crate) fn join(&mut self, a: usize, b: usize) {
        let (ra, rb) = (self.find(a), self.find(b));
        if ra != rb {
            let (lo, hi) = (ra.min(rb), ra.max(rb));
            self.0[hi] = lo;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn roots_are_the_smallest_members_whatever_the_order() {
        let mut a = Sets::new(6);
        a.join(5, 3);
        a.join(3, 1);
        a.join(4, 2);
        let mut b = Sets::new(6);
        b.join(1, 3);
        b.join(2, 4);
        b.join(3, 5);
        for i in 0..6 {
            assert_eq!(a.find(i), b.find(i));
        }
        assert_eq!(a.find(5), 1);
        assert_eq!(a.find(4), 2);
        assert_eq!(a.find(0), 0);
    }
}
