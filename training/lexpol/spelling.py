"""A task text's misspelt words in the training texts' spelling ("set it on the *shlef*" ->
"... *shelf*").

A subword encoder reads a typo as other words' pieces: "shlef" is "sh" "##le" "##f" to MiniLM,
near nothing the gates were fit on, and a hurried user's "put the cube on the shlef" loses the one
word that names shelf-place. :func:`respelled` changes a word only where neither the training
texts (:func:`lexpol.catalogue.training_words`) nor an English word list (pyspellchecker's
frequency list) knows it, and one edit (a letter added, dropped, changed, or two
swapped) makes a training word of it; of several, the commonest English word wins. A typo the
training texts hold already ("open teh door") and a rare real word ("widdershins", "wal") stay, as
do a hyphenated word's parts ("cube-ish") and words of one or two letters. Everything else comes
back character for character, so a text with no such word keeps its embedding and its cache entry.
"""

from __future__ import annotations

import re
from functools import cache

from spellchecker import SpellChecker

from lexpol.catalogue import training_words

__all__ = ["respelled"]

_WORD = re.compile(r"[A-Za-z]+(?:['’-][A-Za-z]+)*")
MIN_LETTERS = 3
"""Shorter words are left alone: one edit reaches too many training words from them."""


@cache
def _english() -> SpellChecker:
    return SpellChecker(language="en", distance=1)


def _spelling(word: str) -> str | None:
    """The training texts' spelling of ``word`` (lower case), None where it stands as it is."""
    known = training_words()
    if len(word) < MIN_LETTERS or not word.isalpha() or word in known:
        return None
    english = _english()
    if word in english.word_frequency:
        return None
    near = [w for w in english.edit_distance_1(word) if w in known]
    return max(near, key=lambda w: (english.word_frequency[w], w)) if near else None


def _cased_as(word: str, like: str) -> str:
    if like.isupper():
        return word.upper()
    return word.capitalize() if like[0].isupper() else word


def respelled(text: str) -> str:
    """``text`` with each word only a typo could make in the training texts' spelling (see the
    module doc); ``text`` itself, character for character, where it has none."""
    def respell(match: re.Match) -> str:
        said = match[0]
        spelt = _spelling(said.lower())
        return said if spelt is None else _cased_as(spelt, said)
    return _WORD.sub(respell, text)
