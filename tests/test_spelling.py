"""Typos in the training texts' spelling, and nothing else touched (``lexpol.spelling``)."""

import pytest

from lexpol.catalogue import training_words
from lexpol.encoder import TextEncoder
from lexpol.spelling import respelled


@pytest.mark.parametrize("text, spelt", [
    ("Lift the cube up and set it on the shlef.", "Lift the cube up and set it on the shelf."),
    ("shove that lever dowm to the bottom", "shove that lever down to the bottom"),
    ("Swepe the cube off the table", "Sweep the cube off the table"),  # its case kept
    ("PUT IT ON THE SHLEF", "PUT IT ON THE SHELF"),
    ("push the contianer away with the stick", "push the container away with the stick"),
])
def test_a_typo_takes_the_training_texts_spelling(text, spelt):
    assert respelled(text) == spelt


@pytest.mark.parametrize("text", [
    "open teh door",                       # a typo the training texts hold already
    "There's a wal in the way",            # an English word (a rare one): not a typo to it
    "turn the tap widdershins, ye swab",   # real words the training texts lack
    "grab the cube-ish thingy",            # a hyphenated word's parts
    "put it in da bin",                    # a word of two letters: too short to tell
    "Open the drawer.",
])
def test_other_words_stay_character_for_character(text):
    assert respelled(text) == text


def test_no_training_word_is_respelled():
    """The gates were fit on the training texts' words: respelling never moves one of them."""
    words = sorted(training_words())
    assert len(words) > 1000
    assert respelled(" ".join(words)) == " ".join(words)


def test_the_goal_encoder_reads_typos_respelled():
    encoder = TextEncoder("all-MiniLM-L6-v2+goal+words", cache=False)
    assert encoder.read_as("Set the cube on the shlef.") == "Set the cube on the shelf."
    assert TextEncoder("all-MiniLM-L6-v2", cache=False).read_as("shlef") == "shlef"
