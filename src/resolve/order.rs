//! The rule dependency graph: an evaluation order in which every joint
//! comes after the joints its rule uses, or the cycles that make one
//! impossible.
//!
//! Tarjan's strongly connected components, iterative so that a chain of
//! thousands of joints cannot overflow the stack. Components come out with
//! every joint's dependencies first, which is exactly an evaluation order,
//! and the walk starts from the joints in tree order so the order is stable.

use std::collections::{HashMap, HashSet, VecDeque};

use crate::source::Span;

/// One link of a cycle: a joint, and where its rule uses the next joint.
pub type Link = (usize, Span);

/// `uses[j]` lists the joints joint `j`'s rule uses, with the span of each
/// use. Returns the evaluation order, or every cycle (one per group of
/// joints that depend on each other), each as a chain of links.
pub fn evaluation_order(uses: &[Vec<(usize, Span)>]) -> Result<Vec<usize>, Vec<Vec<Link>>> {
    const UNSEEN: usize = usize::MAX;
    let n = uses.len();
    let mut index = vec![UNSEEN; n];
    let mut lowlink = vec![0; n];
    let mut on_stack = vec![false; n];
    let mut component_stack: Vec<usize> = Vec::new();
    let mut order = Vec::with_capacity(n);
    let mut cycles = Vec::new();
    let mut next_index = 0;

    for start in 0..n {
        if index[start] != UNSEEN {
            continue;
        }
        // (joint, how many of its uses have been followed)
        let mut walk: Vec<(usize, usize)> = vec![(start, 0)];
        index[start] = next_index;
        lowlink[start] = next_index;
        next_index += 1;
        component_stack.push(start);
        on_stack[start] = true;

        while let Some(&mut (joint, ref mut followed)) = walk.last_mut() {
            let edges = uses.get(joint).map(Vec::as_slice).unwrap_or(&[]);
            if let Some(&(used, _)) = edges.get(*followed) {
                *followed += 1;
                if used >= n {
                    continue;
                }
                if index[used] == UNSEEN {
                    index[used] = next_index;
                    lowlink[used] = next_index;
                    next_index += 1;
                    component_stack.push(used);
                    on_stack[used] = true;
                    walk.push((used, 0));
                } else if on_stack[used] {
                    lowlink[joint] = lowlink[joint].min(index[used]);
                }
                continue;
            }
            walk.pop();
            if let Some(&(parent, _)) = walk.last() {
                lowlink[parent] = lowlink[parent].min(lowlink[joint]);
            }
            if lowlink[joint] != index[joint] {
                continue;
            }
            let mut component = Vec::new();
            while let Some(member) = component_stack.pop() {
                on_stack[member] = false;
                component.push(member);
                if member == joint {
                    break;
                }
            }
            let self_use = edges.iter().any(|&(used, _)| used == joint);
            if component.len() == 1 && !self_use {
                order.push(joint);
            } else {
                cycles.push(cycle_in(uses, &component));
            }
        }
    }
    if cycles.is_empty() {
        Ok(order)
    } else {
        // Report cycles in tree order of their first joint.
        cycles.sort_by_key(|c: &Vec<Link>| c.first().map(|l| l.0));
        Err(cycles)
    }
}

/// A shortest cycle through the first joint (in tree order) of a group of
/// joints that depend on each other.
fn cycle_in(uses: &[Vec<(usize, Span)>], component: &[usize]) -> Vec<Link> {
    let members: HashSet<usize> = component.iter().copied().collect();
    let Some(&start) = component.iter().min() else {
        return Vec::new();
    };
    // Breadth-first from `start` until an edge leads back to it.
    let mut came_from: HashMap<usize, (usize, Span)> = HashMap::new();
    let mut queue = VecDeque::from([start]);
    let mut closing: Option<(usize, Span)> = None;
    'search: while let Some(joint) = queue.pop_front() {
        for &(used, span) in uses.get(joint).map(Vec::as_slice).unwrap_or(&[]) {
            if used == start {
                closing = Some((joint, span));
                break 'search;
            }
            if members.contains(&used) && used != start && !came_from.contains_key(&used) {
                came_from.insert(used, (joint, span));
                queue.push_back(used);
            }
        }
    }
    let Some((last, closing_span)) = closing else {
        return Vec::new();
    };
    let mut chain = vec![(last, closing_span)];
    let mut joint = last;
    while joint != start {
        let Some(&(previous, span)) = came_from.get(&joint) else {
            break;
        };
        chain.push((previous, span));
        joint = previous;
    }
    chain.reverse();
    chain
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::source::FileId;

    fn span(n: usize) -> Span {
        Span::new(FileId(0), n..n + 1)
    }

    #[test]
    fn dependencies_come_first_and_tree_order_is_kept() {
        // 0 uses nothing, 1 uses 3, 2 uses 0, 3 uses 0.
        let uses = vec![
            vec![],
            vec![(3, span(1))],
            vec![(0, span(2))],
            vec![(0, span(3))],
        ];
        assert_eq!(evaluation_order(&uses), Ok(vec![0, 3, 1, 2]));
    }

    #[test]
    fn a_cycle_is_one_chain_starting_at_its_first_joint() {
        // 0 -> 1 -> 2 -> 1, and 2 -> 0: one group {0, 1, 2}.
        let uses = vec![
            vec![(1, span(10))],
            vec![(2, span(11))],
            vec![(1, span(12)), (0, span(13))],
        ];
        let cycles = evaluation_order(&uses).unwrap_err();
        assert_eq!(cycles.len(), 1);
        let joints: Vec<usize> = cycles[0].iter().map(|l| l.0).collect();
        assert_eq!(joints, vec![0, 1, 2]);
    }

    #[test]
    fn a_joint_using_itself_is_a_cycle() {
        let cycles = evaluation_order(&[vec![(0, span(0))]]).unwrap_err();
        assert_eq!(cycles, vec![vec![(0, span(0))]]);
    }

    #[test]
    fn a_long_chain_does_not_overflow() {
        let n = 200_000;
        let uses: Vec<Vec<(usize, Span)>> = (0..n)
            .map(|i| {
                if i + 1 < n {
                    vec![(i + 1, span(i))]
                } else {
                    vec![]
                }
            })
            .collect();
        let order = evaluation_order(&uses).unwrap();
        assert_eq!(order.first(), Some(&(n - 1)));
    }
}
