//! Plans of value-reference lists: a list cut once into the segments its
//! gets or sets are made of, and kept for the next call with an equal list.
//!
//! A master asks for the same value references at every communication
//! point. Cutting a list into runs of consecutive elements of one array
//! ([`crate::access::covered`]) costs a comparison per value reference;
//! recognising a list seen before costs one comparison of the list (a
//! `memcmp`). A plan holds only what the list and the instance's table
//! (which never changes) decide; everything that depends on the state or
//! the values (settable now, finite, within limits) is checked at every
//! call.

/// How many lists an instance keeps the plans of, for each of fmi2GetReal
/// and fmi2SetReal: a master that alternates between more lists than this
/// makes a new plan at each call, which costs what cutting the list does.
const SLOTS: usize = 4;

/// `vrs[at..at + len]` of a list: a run of consecutive elements of one
/// array (`len` ≥ 2), or one value reference of any kind (`len` = 1,
/// which the executing code checks like any single value).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct Segment {
    pub at: u32,
    pub len: u32,
}

impl Segment {
    /// The positions of the segment in its list.
    #[inline(always)]
    pub fn range(self) -> std::ops::Range<usize> {
        self.at as usize..(self.at + self.len) as usize
    }
}

/// One list and its segments.
#[derive(Default)]
struct Plan {
    vrs: Vec<u32>,
    segments: Vec<Segment>,
}

/// The plans of one instance for one function: [`SLOTS`] plans, each
/// made for the list that was new when it was replaced (the oldest first).
/// Their buffers are allocated with the instance, for lists as long as the
/// model has variables, so that no get or set allocates (a longer list,
/// which can only repeat value references, grows them once).
pub(crate) struct Plans {
    plans: Vec<Plan>,
    /// The plan the next new list replaces.
    next: usize,
    /// The plan of the last list.
    last: usize,
}

impl Plans {
    /// Plans with room for lists of `capacity` value references. An unused
    /// plan is that of the empty list, which is right.
    pub fn new(capacity: usize) -> Self {
        let plan = || Plan {
            vrs: Vec::with_capacity(capacity),
            segments: Vec::with_capacity(capacity),
        };
        Self {
            plans: (0..SLOTS).map(|_| plan()).collect(),
            next: 0,
            last: 0,
        }
    }

    /// The segments of `vrs`: those of the plan of an equal list if there
    /// is one, else of a new plan cut by `run` (the length of the segment
    /// that starts at position `k`: at least 1, at most what is left).
    /// The plan used last is tried first. (One copy for gets and sets.)
    #[inline(never)]
    pub fn segments(&mut self, vrs: &[u32], run: &dyn Fn(usize) -> usize) -> &[Segment] {
        let i = match self.plans.get(self.last) {
            Some(p) if p.vrs == vrs => self.last,
            _ => match self.plans.iter().position(|p| p.vrs == vrs) {
                Some(i) => i,
                None => self.make(vrs, run),
            },
        };
        self.last = i;
        &self.plans[i].segments
    }

    /// Makes the plan of `vrs` in place of the oldest (out of line: once per
    /// list).
    #[cold]
    #[inline(never)]
    fn make(&mut self, vrs: &[u32], run: &dyn Fn(usize) -> usize) -> usize {
        if self.plans.len() < SLOTS {
            self.plans.push(Plan::default());
        }
        let i = self.next % self.plans.len();
        self.next = (i + 1) % SLOTS;
        let plan = &mut self.plans[i];
        plan.vrs.clear();
        plan.vrs.extend_from_slice(vrs);
        plan.segments.clear();
        let mut k = 0;
        while k < vrs.len() {
            let len = run(k).clamp(1, vrs.len() - k);
            plan.segments.push(Segment {
                at: position(k),
                len: position(len),
            });
            k += len;
        }
        i
    }
}

impl Default for Plans {
    /// No plans (allocating nothing): the first lists allocate theirs.
    fn default() -> Self {
        Self {
            plans: Vec::new(),
            next: 0,
            last: 0,
        }
    }
}

/// A position in a list as a segment keeps it (an FMI list longer than
/// `u32::MAX` values cannot be passed: `nvr` is a `size_t`, but the values
/// would not fit in memory beside it).
fn position(k: usize) -> u32 {
    u32::try_from(k).expect("a list of value references of fewer than 2^32 entries")
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Runs of 3 starting at even value references, single ones elsewhere.
    fn run(vrs: &[u32]) -> impl Fn(usize) -> usize + '_ {
        |k| {
            if vrs[k].is_multiple_of(2) {
                3
            } else {
                1
            }
        }
    }

    fn cut(p: &mut Plans, vrs: &[u32]) -> Vec<(u32, u32)> {
        p.segments(vrs, &run(vrs))
            .iter()
            .map(|s| (s.at, s.len))
            .collect()
    }

    #[test]
    fn a_list_is_cut_by_its_runs_and_a_run_never_passes_its_end() {
        let mut p = Plans::default();
        assert_eq!(cut(&mut p, &[2, 3, 4, 5, 6]), [(0, 3), (3, 1), (4, 1)]);
        assert_eq!(cut(&mut p, &[1, 2]), [(0, 1), (1, 1)]);
        assert_eq!(cut(&mut p, &[]), []);
    }

    #[test]
    fn an_equal_list_reuses_its_plan_and_a_changed_one_is_cut_anew() {
        let mut p = Plans::default();
        let mut vrs = vec![2, 3, 4, 9];
        assert_eq!(cut(&mut p, &vrs), [(0, 3), (3, 1)]);
        // The same list: the plan's segments, whatever `run` says now.
        let seen = p.segments(&vrs, &|_| 1).len();
        assert_eq!(seen, 2);
        // Changed in place, same length: a new plan.
        vrs[0] = 1;
        assert_eq!(cut(&mut p, &vrs), [(0, 1), (1, 1), (2, 2)]);
        let used = p.plans.iter().filter(|q| !q.vrs.is_empty()).count();
        assert_eq!(used, 2, "the first list's plan is kept");
    }

    #[test]
    fn more_lists_than_slots_replace_the_oldest_plan() {
        let mut p = Plans::default();
        for first in 0..SLOTS as u32 + 2 {
            cut(&mut p, &[2 * first + 1]);
        }
        assert_eq!(p.plans.len(), SLOTS);
        let kept: Vec<u32> = p.plans.iter().map(|q| q.vrs[0]).collect();
        // Lists 1 and 3 (the oldest) were replaced by 9 and 11.
        assert_eq!(kept, [9, 11, 5, 7]);
        // A replaced list is cut again, correctly.
        assert_eq!(cut(&mut p, &[1]), [(0, 1)]);
    }
}
