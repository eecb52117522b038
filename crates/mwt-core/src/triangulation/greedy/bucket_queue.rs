//! A monotone priority queue for non-negative f64 keys: a calendar of
//! buckets by `sqrt(key) / width`, where only the current bucket is kept
//! sorted. Pushing is an append; each bucket is sorted once when reached.
//! Much faster than a binary heap when most items are pushed long before
//! they are popped (the greedy triangulation's candidate pairs).
//!
//! Items pop in exactly the order of `T: Ord`, provided `T`'s order sorts by
//! the key first (the bucket index is monotone in the key). Items pushed
//! with a key below the current bucket (allowed) go to a small heap that
//! competes with the current bucket.

use std::cmp::Reverse;
use std::collections::BinaryHeap;

pub struct BucketQueue<T: Ord + Copy> {
    inv_width: f64,
    buckets: Vec<Vec<T>>,
    cur: usize,
    /// The current bucket, sorted descending (minimum at the end).
    sorted: Vec<T>,
    late: BinaryHeap<Reverse<T>>,
    len: usize,
}

impl<T: Ord + Copy> BucketQueue<T> {
    /// Buckets of `width` in sqrt(key), covering keys up to `max_key`
    /// (larger keys share the last bucket).
    pub fn new(width: f64, max_key: f64) -> Self {
        let nb = (max_key.max(0.0).sqrt() / width).floor() as usize + 2;
        BucketQueue {
            inv_width: 1.0 / width,
            buckets: (0..nb).map(|_| Vec::new()).collect(),
            cur: 0,
            sorted: Vec::new(),
            late: BinaryHeap::new(),
            len: 0,
        }
    }

    #[inline]
    fn bucket(&self, key: f64) -> usize {
        let b = (key.max(0.0).sqrt() * self.inv_width) as usize;
        b.min(self.buckets.len() - 1)
    }

    pub fn len(&self) -> usize {
        self.len
    }

    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    #[inline]
    pub fn push(&mut self, key: f64, item: T) {
        self.len += 1;
        let b = self.bucket(key);
        if b <= self.cur {
            self.late.push(Reverse(item));
        } else {
            self.buckets[b].push(item);
        }
    }

    /// Make the current bucket non-empty (or the queue is empty).
    fn settle(&mut self) {
        while self.sorted.is_empty() && self.late.is_empty() {
            if self.cur + 1 >= self.buckets.len() {
                return;
            }
            self.cur += 1;
            self.sorted = std::mem::take(&mut self.buckets[self.cur]);
            self.sorted.sort_unstable_by(|a, b| b.cmp(a));
        }
    }

    pub fn peek(&mut self) -> Option<T> {
        self.settle();
        match (self.sorted.last(), self.late.peek()) {
            (Some(&a), Some(&Reverse(b))) => Some(a.min(b)),
            (Some(&a), None) => Some(a),
            (None, Some(&Reverse(b))) => Some(b),
            (None, None) => None,
        }
    }

    pub fn pop(&mut self) -> Option<T> {
        self.settle();
        let take_sorted = match (self.sorted.last(), self.late.peek()) {
            (Some(a), Some(Reverse(b))) => a <= b,
            (Some(_), None) => true,
            (None, Some(_)) => false,
            (None, None) => return None,
        };
        self.len -= 1;
        if take_sorted {
            self.sorted.pop()
        } else {
            self.late.pop().map(|Reverse(x)| x)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pops_in_order_with_late_pushes() {
        // Items (key bits, id): total order by key first.
        let mut q: BucketQueue<(u64, u32)> = BucketQueue::new(0.5, 100.0);
        let keys = [3.0f64, 0.1, 99.0, 7.5, 7.5, 0.0, 50.0, 200.0];
        for (i, &k) in keys.iter().enumerate() {
            q.push(k, (k.to_bits(), i as u32));
        }
        let mut out = Vec::new();
        while let Some((k, i)) = q.pop() {
            if i == 3 {
                // A late push below the current position still comes out next.
                q.push(1.0, (1.0f64.to_bits(), 100));
            }
            out.push((f64::from_bits(k), i));
        }
        let ks: Vec<f64> = out.iter().map(|x| x.0).collect();
        assert_eq!(ks, vec![0.0, 0.1, 3.0, 7.5, 1.0, 7.5, 50.0, 99.0, 200.0]);
        assert!(q.is_empty());
    }
}
