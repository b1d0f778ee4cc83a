"""The goal phrasing: what a task text asks for, less the start state it names."""

import pytest

from lexpol.phrasing import goal_phrasing, is_state_word


@pytest.mark.parametrize(("text", "goal"), [
    # a clause that only describes the state goes; its subject stands in for "it"
    ("the door is shut: swing it open", "swing the door open"),
    ("The drawer is out, shove it home.", "shove the drawer home"),
    ("the drawer's open; close it", "close the drawer"),
    ("the window is already wide open, then slide it closed", "slide the window closed"),
    # a state word on the object the verb acts on goes
    ("open the shut door", "open the door"),
    ("Close the pulled-out drawer.", "close the drawer"),
    ("get the closed door open", "get the door open"),
    ("close the drawer that is open", "close the drawer"),
])
def test_the_start_state_is_dropped(text, goal):
    assert goal_phrasing(text) == goal


@pytest.mark.parametrize("text", [
    "Open the drawer.",                                # nothing to drop: unchanged to the character
    "turn the lock to the locked position",            # after a preposition it is the goal
    "the button is behind a wall: press it from above",  # where a thing is names the task
    "the door is shut",                                # nothing would be left
    "push the red block to the goal",
    "leave the faucet on",
    "pick up the puck",
])
def test_texts_that_name_no_start_state_come_back_unchanged(text):
    assert goal_phrasing(text) == text


def test_state_words():
    assert all(map(is_state_word, ["open", "closed", "pulled-out", "locked", "off"]))
    assert not any(map(is_state_word, ["door", "red", "bed", "press", "side"]))
