"""A question back instead of a guess: "So it's Mei's?" before a doubtful owner is stored.

An answer whose understanding is below the confirmation threshold
(:attr:`actowl.language.base.Interpretation.confirm`) is not stored as an owner: the session
logs it as not understood (effect ``none``, the learner unchanged, as for a clarification) and
opens a :class:`Confirmation` for the party that gave it. :func:`yes_no` reads the reply; a
"yes" stores the owner, a "no" closes the question (the object is asked again later), and a
reply that names an owner is read as a new answer (:meth:`Session.confirm
<actowl.app.session.Session.confirm>`).
"""

from __future__ import annotations

import re
import unicodedata
from dataclasses import dataclass
from typing import Any

from actowl.scenes.scene import SHARED

#: Replies that say yes / no, in the languages the rules read (whole reply, punctuation aside).
_YES = re.compile(
    r"^(?:yes|yeah|yep|yup|y|right|correct|exactly|sure|ok|okay|that's\s+right|it\s+is|indeed"
    r"|ja|jawohl|genau|richtig|oui|ouais|exactement|sí|si|claro|exacto|certo|sim|esatto"
    r"|はい|うん|そう|そうです|そうだよ|是|是的|对|對|对的|嗯|네|예|맞아요|맞아)"
    r"(?:\s+(?:it\s+is|it's|that's\s+right|please|thanks|thank\s+you))?$",
    re.IGNORECASE,
)
_NO = re.compile(
    r"^(?:no|nope|nah|n|wrong|not\s+really|it\s+isn't|it's\s+not|incorrect|nein|nee|falsch|non"
    r"|pas\s+du\s+tout|nada|não|いいえ|いや|違う|ちがう|違います|不是|不对|不|아니요|아니|아뇨)$",
    re.IGNORECASE,
)


def yes_no(reply: str) -> bool | None:
    """True for a yes, False for a no, None for anything else (read it as an answer)."""
    text = unicodedata.normalize("NFKC", str(reply)).strip().casefold()
    text = re.sub(r"[\s.!?,。！？、~]+$", "", re.sub(r"^[\s,.!]+", "", text))
    text = re.sub(r"\s+", " ", text)
    if _YES.match(text):
        return True
    if _NO.match(text):
        return False
    return None


def confirmation_text(owner: str, responder: str | None) -> str:
    """ "So it's Mei's?" ("So it's yours?" to the owner, "So it's shared?", a group's names)."""
    if owner == responder:
        return "So it's yours?"
    if owner == SHARED:
        return "So it's shared by everyone?"
    names = [n[:1].upper() + n[1:] for n in owner.split("+")]
    if len(names) > 1:
        return f"So it's {' and '.join(names)}'s together?"
    return f"So it's {names[0]}'s?"


@dataclass(frozen=True)
class Confirmation:
    """An owner understood with too little confidence, waiting for "yes" or "no".

    Attributes
    ----------
    object_id : str
    owner : str
        The understood owner (an owner, ``shared`` or a group label).
    confidence : float
        The understanding's confidence (below the threshold).
    text : str
        The question ("So it's Mei's?").
    responder, answer_text, seen_at, client
        The waiting answer: who gave it, its words, when, and its client if it named one.
    reason : str
        How the answer was read.
    """

    object_id: str
    owner: str
    confidence: float
    text: str
    responder: str | None
    answer_text: str
    seen_at: str | None = None
    client: str | None = None
    reason: str = ""

    def to_json(self) -> dict[str, Any]:
        return {
            "object": self.object_id,
            "owner": self.owner,
            "confidence": round(float(self.confidence), 6),
            "question": self.text,
        }
