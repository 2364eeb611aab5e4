//! Production nodes: their memories are the match sets; tokens arriving and leaving are
//! the match-set changes the matcher reports.
//!
//! At the end of each call (WME added or removed, rule added or excised) the changes it
//! produced are put in canonical order: per rule, retractions then assertions, each by
//! token, with an assertion and a retraction of one token in the same call cancelled.
//! That is the order the brute-force matcher reports, whatever join order and activation
//! order the network used.

use super::alpha::PAD;
use super::beta::Kind;
use super::network::Rete;
use super::{Ctx, MatchChange, MatchId, RuleId, Token};
use crate::wm::WmeId;
use std::cmp::Ordering;

impl Rete {
    /// A token arrives at production node `node`: a new instantiation, named by the next
    /// serial number.
    #[inline(always)]
    pub(crate) fn prod_left(&mut self, node: u32, t: u32, cx: &Ctx) {
        self.mem_insert(node, t, &[PAD; 3], cx.wm);
        let i = t as usize;
        if self.match_ids.len() <= i {
            self.match_ids.resize(i + 1, 0);
        }
        self.match_ids[i] = self.next_match_id;
        self.next_match_id += 1;
        self.record(node, t, true);
    }

    /// Report token `t` of production node `node` as asserted or retracted.
    #[inline(always)]
    pub(crate) fn record(&mut self, node: u32, t: u32, assert: bool) {
        let Kind::Prod { rule, .. } = self.nodes[node].kind else {
            return;
        };
        let token = Token {
            wmes: self.token_wmes(node, t),
        };
        let rule = RuleId(rule);
        let id = MatchId(self.match_ids[t as usize]);
        if assert {
            self.call_asserts.push((id.0, t));
        }
        self.changes.push(if assert {
            MatchChange::Assert { rule, token, id }
        } else {
            MatchChange::Retract { rule, token, id }
        });
    }

    /// The WMEs of production token `t`, in the rule's order of positive patterns.
    #[inline(always)]
    pub(crate) fn token_wmes(&self, node: u32, t: u32) -> Box<[WmeId]> {
        let Kind::Prod { slots, .. } = &self.nodes[node].kind else {
            return Box::new([]);
        };
        let mut out = vec![WmeId(0); slots.len()].into_boxed_slice();
        let (mut cur, mut depth) = (t, self.nodes[node].depth);
        for &(d, pos) in slots.iter() {
            cur = self.toks.up(cur, depth - (d + 1));
            depth = d + 1;
            out[pos as usize] = WmeId(self.toks.pool[cur].wme);
        }
        out
    }

    /// Put the changes of the call that is ending in canonical order.
    pub(crate) fn finish_call(&mut self) {
        self.sweep_buckets_if_many();
        let (mark, len) = (self.mark, self.changes.len());
        if self.canonical && len - mark > 1 {
            let seg = &mut self.changes[mark..];
            let first = kind(&seg[0]);
            if seg.iter().all(|c| kind(c) == first) {
                // One kind only (the common case): no token can occur twice.
                if seg.len() > KEYED_FROM {
                    self.sort_by_token(mark);
                } else {
                    seg.sort_unstable_by(by_token);
                }
            } else {
                seg.sort_unstable_by(|a, b| by_token(a, b).then(kind(a).cmp(&kind(b))));
                // Cancel: the net effect per token is one assert, one retract or nothing.
                // Of a token's changes, the match known before the call is the one
                // retracted and not asserted in it, the match alive after it the one
                // asserted and not retracted; when both exist the match did not change,
                // and the live token keeps the name its consumers know.
                let (mut write, mut i) = (mark, mark);
                while i < len {
                    let mut j = i;
                    while j < len && by_token(&self.changes[i], &self.changes[j]) == Ordering::Equal
                    {
                        j += 1;
                    }
                    let group = &self.changes[i..j];
                    let unmatched = |c: &MatchChange| {
                        let k = kind(c);
                        !group.iter().any(|d| kind(d) != k && id_of(d) == id_of(c))
                    };
                    let before = (i..j)
                        .find(|&x| kind(&self.changes[x]) == 0 && unmatched(&self.changes[x]));
                    let after = (i..j)
                        .find(|&x| kind(&self.changes[x]) == 1 && unmatched(&self.changes[x]));
                    match (before, after) {
                        (Some(old), Some(new)) => {
                            let (old, new) = (id_of(&self.changes[old]), id_of(&self.changes[new]));
                            if let Some(&(_, t)) = self.call_asserts.iter().find(|a| a.0 == new.0) {
                                self.match_ids[t as usize] = old.0;
                            }
                        }
                        (Some(x), None) | (None, Some(x)) => {
                            self.changes.swap(write, x);
                            write += 1;
                        }
                        (None, None) => {}
                    }
                    i = j;
                }
                self.changes.truncate(write);
                // Retractions before assertions per rule; the sort is stable, so each
                // part stays in token order.
                self.changes[mark..]
                    .sort_by(|a, b| rule_of(a).cmp(&rule_of(b)).then(kind(a).cmp(&kind(b))));
            }
        }
        self.mark = self.changes.len();
        self.call_asserts.clear();
    }
}

/// Above this many changes in one call, [`Rete::sort_by_token`] orders them.
const KEYED_FROM: usize = 24;

impl Rete {
    /// Sort the changes from `mark` on by [`by_token`], as `sort_unstable_by(by_token)`
    /// would, but on keys: a call that completes hundreds of matches (Miss Manners'
    /// proposals when the context changes) made comparisons that chased two tokens'
    /// boxes and compared their equal leading WMEs each time. A position where every
    /// token has the same WME (the state's, say) cannot decide an order, so the keys are
    /// the rule and the WMEs at the positions that differ, three at a time: changes whose
    /// keys tie are ordered by the next three. Tokens of one rule have one length, and
    /// positions past a token's end count as 0.
    fn sort_by_token(&mut self, mark: usize) {
        let seg = &self.changes[mark..];
        let first = &token_of(&seg[0]).wmes;
        let longest = seg
            .iter()
            .map(|c| token_of(c).wmes.len())
            .max()
            .unwrap_or(0);
        let wme_at = |c: &MatchChange, p: usize| token_of(c).wmes.get(p).map_or(0, |w| w.0);
        let varying: Vec<usize> = (0..longest)
            .filter(|&p| {
                let w = first.get(p).map_or(0, |w| w.0);
                seg.iter().any(|c| wme_at(c, p) != w)
            })
            .collect();
        let (mut keys, mut moved) = std::mem::take(&mut self.scratch_order);
        keys.clear();
        moved.clear();
        keys.extend((0..seg.len() as u32).map(|i| (0, i)));
        order_by_positions(&mut keys, seg, &varying, true);
        moved.extend(self.changes.drain(mark..));
        for &(_, i) in &keys {
            let c = std::mem::replace(&mut moved[i as usize], placeholder());
            self.changes.push(c);
        }
        moved.clear();
        self.scratch_order = (keys, moved);
    }
}

/// Sort `keys` (change indices into `seg`) by the rule (when `rule`) and the WMEs at
/// `positions`, three positions per pass; runs that tie go on to the next three.
fn order_by_positions(
    keys: &mut [(u128, u32)],
    seg: &[MatchChange],
    positions: &[usize],
    rule: bool,
) {
    let (now, rest) = positions.split_at(positions.len().min(3));
    for k in keys.iter_mut() {
        let c = &seg[k.1 as usize];
        let t = &token_of(c).wmes;
        let mut key = if rule { u128::from(rule_of(c).0) } else { 0 };
        for &p in now {
            key = key << 32 | u128::from(t.get(p).map_or(0, |w| w.0));
        }
        k.0 = key;
    }
    keys.sort_unstable_by_key(|k| k.0);
    if rest.is_empty() {
        return;
    }
    let mut i = 0;
    while i < keys.len() {
        let mut j = i + 1;
        while j < keys.len() && keys[j].0 == keys[i].0 {
            j += 1;
        }
        if j - i > 1 {
            order_by_positions(&mut keys[i..j], seg, rest, false);
        }
        i = j;
    }
}

/// What a moved-out change leaves behind (an empty token allocates nothing).
fn placeholder() -> MatchChange {
    MatchChange::Retract {
        rule: RuleId(0),
        token: Token { wmes: Box::new([]) },
        id: MatchId(0),
    }
}

fn rule_of(c: &MatchChange) -> RuleId {
    match c {
        MatchChange::Assert { rule, .. } | MatchChange::Retract { rule, .. } => *rule,
    }
}

fn id_of(c: &MatchChange) -> MatchId {
    match c {
        MatchChange::Assert { id, .. } | MatchChange::Retract { id, .. } => *id,
    }
}

fn token_of(c: &MatchChange) -> &Token {
    match c {
        MatchChange::Assert { token, .. } | MatchChange::Retract { token, .. } => token,
    }
}

/// 0 for retractions, 1 for assertions (retractions come first).
fn kind(c: &MatchChange) -> u8 {
    match c {
        MatchChange::Retract { .. } => 0,
        MatchChange::Assert { .. } => 1,
    }
}

fn by_token(a: &MatchChange, b: &MatchChange) -> Ordering {
    rule_of(a)
        .cmp(&rule_of(b))
        .then_with(|| token_of(a).cmp(token_of(b)))
}
