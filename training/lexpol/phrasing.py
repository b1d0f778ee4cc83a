"""What a task description asks for, less what it says about the start state.

"open the shut door" and "the door is shut: swing it open" ask for door-open, but they also name
door-close's goal ("shut"). A frozen sentence encoder pools every word, and a word mean has no
order, so both features put such a text beside its near-opposite's. :func:`goal_phrasing` drops
the two ways an English imperative names the state it starts from:

- a clause that only describes a thing's state ("the drawer is out", "the door is shut"); its
  subject then stands in for "it" in the rest ("the drawer is out, shove it home" -> "shove the
  drawer home"). A clause that says where a thing is ("the button is behind a wall") says which
  task it is, and stays;
- a state word between the determiner and the noun of what the verb acts on ("open the *shut*
  door", "close the *pulled-out* drawer"), or in a relative clause after it ("close the drawer
  *that is open*"). After a preposition a state word names the goal ("turn the lock to the
  *locked* position"), and stays.

A state word is a participle in ``-ed`` or one of :data:`STATE_WORDS`. These are rules for
imperatives, not a parser: a text none of them matches comes back unchanged, character for
character (so its embedding, and the embedding cache, are those of the original).
"""

from __future__ import annotations

import re

__all__ = ["STATE_WORDS", "goal_phrasing", "is_state_word"]

STATE_WORDS = frozenset("open shut ajar out in on off up down".split())
"""Words that name a state on their own (participles in ``-ed`` are state words too)."""

_DETERMINERS = frozenset("the a an this that its your my our".split())
_COPULAS = frozenset("is are was were stands sits remains stays looks seems".split())
_RELATIVES = frozenset("that which".split())
_PREPOSITIONS = frozenset("to into toward towards onto in at on from of for over under with by "
                          "until till".split())
_DEGREE = frozenset("already still fully partly partially now currently wide all the way halfway "
                    "completely and".split())
"""Words a state predicate may carry besides state words ("is already wide open")."""

_CLAUSE_BREAK = re.compile(r"\s*(?:[,:;.!?]+|\bthen\b)\s*")
_WORD = re.compile(r"[a-z']+(?:-[a-z']+)*")


def is_state_word(word: str) -> bool:
    """Whether ``word`` (or a part of a hyphenated one: "pulled-out") names a state."""
    return any(p in STATE_WORDS or (len(p) > 3 and p.endswith("ed")) for p in word.split("-"))


def _is_state_predicate(words: list[str]) -> bool:
    rest = [w for w in words if w not in _DEGREE]
    return bool(rest) and all(is_state_word(w) for w in rest)


def _state_clause_subject(words: list[str]) -> list[str] | None:
    """The subject of a clause that only describes its state ("the drawer is out"), else None."""
    if len(words) < 3 or words[0] not in _DETERMINERS:
        return None
    for i, w in enumerate(words[1:], 1):
        if w in _COPULAS and i >= 2:
            return words[:i] if _is_state_predicate(words[i + 1:]) else None
        if w.endswith("'s"):  # "the drawer's open"
            return words[:i] + [w[:-2]] if _is_state_predicate(words[i + 1:]) else None
    return None


def _drop_state_modifiers(words: list[str], subject: list[str] | None) -> list[str]:
    out: list[str] = []
    for i, w in enumerate(words):
        if w in _RELATIVES and i + 1 < len(words) and words[i + 1] in _COPULAS \
                and _is_state_predicate(words[i + 2:]):
            break  # "... the drawer that is open"
        if w == "it" and subject:
            out.extend(subject)
            continue
        attributive = (i + 1 < len(words) and out and out[-1] in _DETERMINERS
                       and not (len(out) > 1 and out[-2] in _PREPOSITIONS))
        if attributive and is_state_word(w):
            continue
        out.append(w)
    return out


def goal_phrasing(text: str) -> str:
    """``text`` less the start state it names (see the module doc); unchanged where it names
    none, or where nothing but a state description would be left."""
    clauses = [_WORD.findall(c) for c in _CLAUSE_BREAK.split(text.lower())]
    clauses = [c for c in clauses if c]
    kept, subject = [], None
    for words in clauses:
        described = _state_clause_subject(words)
        if described is None:
            kept.append(words)
        else:
            subject = described
    if not kept:
        return text
    out = [_drop_state_modifiers(words, subject) for words in kept]
    if out == clauses:
        return text
    return " ".join(w for words in out for w in words)
