"""Understanding an answer by its structure: which part of a story decides the owner.

People tell stories: "It's Kenji's — no wait, it's Mei's", "It used to be Dad's, but he handed
it down to Sota", "Ana uses it all the time, but it's actually Marco's", "Ask Mei". The names in
such an answer are not all owners. :func:`read` finds the structure first and lets the rules
read only the part that says who owns it now:

* **hand-overs** — a verb that moves ownership, with its direction: "gave / handed down / sold /
  passed it to Y" and "bought it for Y" make Y the owner, "borrowed it from Y" keeps Y the owner,
  "X lent it to Y" keeps X, "X got it from Y" makes X; "X just borrowed it" says X is not;
* **deferral** — "ask Mei", "check with my dad", "Sota would know", "Meiに聞いて": the person
  named is a suggested responder (:attr:`Interpretation.suggest`), never the owner; a deferral
  alone is ``unknown``;
* **possessives about other things** — "Mio's has a sticker", "mine's in my room" speak of
  another object and are dropped;
* **discourse markers** — the answer is cut into parts at corrections ("no wait", "scratch
  that", "actually", "sorry, I misspoke"), contrasts ("but", "however") and concessions
  ("although", "even though"): a concession's clause never decides; among the parts that name
  an owner, a present one beats a past one ("used to be", "was", "originally"), an ownership
  claim beats a mere use ("uses it", "keeps it"), and otherwise the last word wins;

An answer with none of these is read whole, exactly as before. Every reading that crosses a
correction or contrast to reach its owner is multiplied by :data:`STRUCTURE_FACTOR`.
"""

from __future__ import annotations

import re
from collections.abc import Callable, Sequence
from dataclasses import dataclass, replace

from actowl.language.base import UNKNOWN, Interpretation

#: Factor on the confidence of an owner read from one part of a story told in several
#: (a correction, a contrast, a tense change or a hand-over): the part was chosen by a rule, so
#: the answer is less plain than a single claim. The same as the correction factor of a plain
#: "Taro's? No, mine." (rules.CORRECTION_FACTOR).
STRUCTURE_FACTOR = 0.9

#: Titles before a name ("Professor Ma", "Frau Weber", "Dr. Li").
_TITLE = (
    r"(?:(?:professor|prof\.?|dr\.?|mr\.?|mrs\.?|ms\.?|miss|herr|frau|madame|monsieur|mme\.?|"
    r"señora?|sra?\.?|don|doña|profesora?|professeur|professore|sensei)\s+)?"
)
_NAME = rf"({_TITLE}(?:my|our|your|the|his|her|their)\s+[^\W\d_]+|{_TITLE}[^\W\d_][\w\-]*)"
_OBJ = r"(?:\s+(?:it|this|that|them|this\s+one|that\s+one|one))?"

#: Hand-overs: (pattern, whose it is). Group "to" is the receiver, "giver" the subject.
_TRANSFERS: list[tuple[re.Pattern[str], str]] = [
    (re.compile(p, re.IGNORECASE), who)
    for p, who in [
        (rf"(?:(?P<giver>[^\W\d_][\w\-]*)(?:'s|\s+is|\s+has\s+been)?\s+)?(?:has\s+|had\s+|just\s+)?(?:lent|lends|loaned|lend|lending)"
         rf"{_OBJ}\s+(?:out\s+)?to\s+{_NAME}", "giver"),
        (rf"(?:[^\W\d_][\w\-]*\s+)?(?:has\s+|had\s+|just\s+|then\s+)*(?:gave|given|give|gives|handed|hands|hand|passed|passes|sold|sells|gifted|donated|"
         rf"left|bequeathed|presented|transferred|offered){_OBJ}(?:\s+(?:down|on|over|back|away))?"
         rf"\s+to\s+(?P<to>{_NAME[1:-1]})", "to"),
        (rf"(?:[^\W\d_][\w\-]*\s+)?(?:has\s+|had\s+|just\s+)*(?:bought|buy|got|get|made|make|ordered|picked\s+up|brought|knitted|built)"
         rf"{_OBJ}\s+(?:specially\s+|especially\s+|just\s+)?for\s+"
        rf"(?!(?:his|her|my|their|our|the)\s+(?:birthday|christmas|anniversary|graduation|trip|"
        rf"work|school|project|room|class|office|own|new|first)\b)(?P<to>{_NAME[1:-1]})", "to"),
        (rf"\b(?:present|gift|cadeau)\s+(?:from\s+{_NAME}\s+)?(?:for|to)\s+(?P<to>{_NAME[1:-1]})", "to"),
        (rf"(?:[^\W\d_][\w\-]*\s+)?(?:have\s+|had\s+|just\s+|am\s+|'m\s+)*(?:borrowed|borrowing){_OBJ}\s+from\s+(?P<to>{_NAME[1:-1]})", "to"),
        (rf"(?:(?P<giver>[^\W\d_][\w\-]*)\s+)(?:got|received|inherited|has\s+got){_OBJ}"
         rf"(?:\s+as\s+a\s+\w+|\s+(?:for|on|at)\s+(?:his|her|my|their|the)\s+\w+)*\s+from\s+{_NAME}", "giver"),
        (rf"\b(?:present|gift|hand-me-down)\s+from\s+(?P<to>{_NAME[1:-1]})", "me"),
        (rf"\bI(?:'ve|\s+have|'d|\s+had)\s+had\s+(?P<to>it|this|that){_OBJ}", "me"),
    ]
]  # fmt: skip
#: Subject pronouns of a giver, whom "he gave it to me" names when one owner is named.
_THIRD_PERSON = frozenset("he she il elle er sie él ella lui lei ele".split())
#: "Will just borrowed it", "Dai is borrowing it": a borrower is not the owner.
_BORROWER = re.compile(
    r"[^\W\d_][\w\-]*\s+(?:just\s+|only\s+)?(?:borrowed|is\s+borrowing|borrows|has\s+borrowed)"
    rf"{_OBJ}(?!\s+from)",
    re.IGNORECASE,
)
_DEFERRALS: list[re.Pattern[str]] = [
    re.compile(p, re.IGNORECASE)
    for p in [
        rf"\b(?:ask|asking|check\s+with|talk\s+to|try|go\s+ask|better\s+ask)\s+{_NAME}",
        rf"\b{_NAME}\s*(?:'ll|'d|\s+(?:would|might|may|will|should|could|must))\s+(?:probably\s+|definitely\s+|surely\s+)?know\b",
        rf"\b(?:a\s+)?question\s+for\s+{_NAME}",
        rf"\b{_NAME}\s+(?:might|may|would|will|should|could)(?:\s+(?:do|have\s+an\s+idea))?\s*(?=[.!]|$)",
        rf"\b{_NAME}\s+(?:will|would|can|could|might|should)\s+(?:be\s+able\s+to\s+)?tell\s+you\b",
        rf"\b{_NAME}(?:'s|\s+is)\s+(?:the\s+)?(?:one|person|guy|girl|expert)\s+(?:to\s+ask|who\s+knows|who'd\s+know|to\s+talk\s+to)\b",
        rf"\bonly\s+{_NAME}\s+(?:knows|would\s+know|can\s+tell\s+you)\b",
        rf"\b{_NAME}\s+(?:knows|can\s+tell\s+you|could\s+tell\s+you)\b",
        r"(\S+?)(?:に(?:聞|訊|きい|確認)|が(?:知って|わかる)|なら(?:知って|わかる|分かる))",
    ]
]
_VOCATIVE = re.compile(
    r"^\s*[^\W\d_][\w\-]*\s*,(?=\s*(?:it's|it\s+is|that's|no,?|yes,?)?\s*(?:mine|my\s+\w+)\b)",
    re.IGNORECASE,
)
#: Possessive pronouns that point back to a person named before ("Ask Yui, it's hers").
_BACK_PRONOUN = re.compile(r"\b(?:hers|his|her's|theirs)\b(?!\s+[^\W\d_])", re.IGNORECASE)
_BACK_DETERMINER = re.compile(
    r"\b(it's|that's|it\s+is|that\s+is)\s+(?:his|her|their)\b", re.IGNORECASE
)
_JA_BACK_PRONOUN = re.compile(r"(?:彼女|彼|あの人|その人)の")
#: Statements about another object: "Mio's has a sticker", "mine's in my room".
_OTHER_THING = re.compile(
    r"(?<![\w'])(?!(?:nobody|everyone|everybody|anyone|anybody|someone|somebody|no\s+one)'s)"
    r"(?:[^\W\d_][\w\-]*'s|\bmine|\bhers|\bhis|\btheirs|\byours)(?:'s)?\s+(?:is|has|was|are|"
    r"'s\s+in|'s\s+on|'s\s+got|got|in|on|at|is\s+in|is\s+the|está|est|ist|a|hat|tiene|tient|ha|è|war|était)\b[^.,;!?。、]*",
    re.IGNORECASE,
)
_PLACE = re.compile(
    r"\b(?:from|at|round)\s+(?:(?:his|her|my|their|our|the)\s+)?(?:[^\W\d_][\w\-]*'s\s+)?"
    r"(?:place|house|flat|room|home|office|party|wedding|work|school)\b",
    re.IGNORECASE,
)
_MARKERS = re.compile(
    r"(?P<correction>\bno\s+wait\b|\bwait,?\s+no\b|\bactually,?\s+no\b|\bno,?\s+actually\b"
    r"|\bscratch\s+that\b|\bsorry,?\s+i\s+misspoke\b|\bi\s+misspoke\b|\bno\s+sorry\b"
    r"|\bno,?\s+hold\s+on\b|\bhold\s+on\b|\bi\s+mean\b|\bor\s+rather\b|\bcorrection\b|\bno\s+no\b"
    r"|\bmy\s+mistake\b|\bsorry,?\s+no\b|\bwait\b|\bactually\b|\bno\b(?=\s*,)|\bhang\s+on\b|\bnope\b"
    r"|\boops\b|\bi\s+meant\b|\bno\b(?=\s+(?:that's|it's|its|it\s+is|that\s+is|this\s+is|this\s+one's)))"
    r"|(?P<contrast>\bbut\b|\bhowever\b|\bwhereas\b|\byet\b(?=\s*,)|けど|けれど|のに"
    r"|(?<=,)\s*so\b(?=\s+(?:it|this|that|the))|\bso\s+(?=(?:it's|it\s+is|this\s+one's|it\s+must))"
    r"|,?\s*\band\s+(?=(?:this|that|the)\s+(?:[^\W\d_]+\s+){0,3}?(?:one|thing)\b))"
    r"|(?P<concession>\balthough\b|\beven\s+though\b|\beven\s+if\b|\bthough\b(?=\s+\w)|\bwhile\b)",
    re.IGNORECASE,
)
_PAST = re.compile(
    r"\bused\s+to\b|\bwas\b|\bwere\b|\boriginally\b|\bbefore\b|\bhad\s+been\b|\bformerly\b"
    r"|\bonce\b|昔|前は|もと",
    re.IGNORECASE,
)
_PRESENT = re.compile(r"\bnow\b|\bthese\s+days\b|\bcurrently\b|\bsince\b|今は|今", re.IGNORECASE)
_USE = re.compile(
    r"\b(?:uses?|using|used|keeps?|kept|set\s+it\s+up|sets\s+it\s+up|takes?|has\s+it|plays\s+with)"
    r"\b|使",
    re.IGNORECASE,
)
_CLAIM = re.compile(
    r"'s\b|\bmine\b|\bbelongs?\b|\bowns?\b|\bhis\b|\bhers\b|の|\bours\b|\btheirs\b", re.I
)


@dataclass(frozen=True)
class _Part:
    text: str
    marker: str  # "" | correction | contrast | concession
    reading: Interpretation

    @property
    def claims(self) -> bool:
        r = self.reading
        return r.owner != UNKNOWN or bool(r.members) or r.unresolved_relation

    @property
    def past(self) -> bool:
        return bool(_PAST.search(self.text)) and not _PRESENT.search(self.text)

    @property
    def use_only(self) -> bool:
        return bool(_USE.search(self.text)) and not _CLAIM.search(_USE.sub(" ", self.text))


def _resolve(
    phrase: str, parse: Callable[[str], Interpretation], named: Sequence[str], japanese: bool
) -> str | None:
    """The one owner a phrase names ("Mei", "my brother", "お母さん", "her"), else None."""
    phrase = phrase.strip()
    first = phrase.split()[0] if phrase.split() else ""
    if re.fullmatch(r"(?i)her|him|them|she|he", first):
        return named[0] if len(named) == 1 else None
    reading = parse(f"{phrase}の" if japanese else f"it's {phrase}'s")
    if reading.owner == UNKNOWN or "+" in reading.owner:
        return None
    return reading.owner


def read(
    text: str,
    parse: Callable[[str], Interpretation],
    responder: str | None,
    named: Sequence[str],
) -> Interpretation:
    """The understanding of ``text`` (English-normalised) by its structure.

    ``parse`` reads a piece of text with the rules; ``named`` are the owners named in the
    whole answer, in order (whom "her" in "ask her" refers to when there is exactly one).
    """
    suggest: str | None = None
    structured = False
    # "Dai, è mio": a name alone before a first-person claim is the person addressed.
    text = _VOCATIVE.sub(" ", text)
    # Deferral: the person named is whom to ask, not the owner.
    for pattern in _DEFERRALS:
        for m in list(pattern.finditer(text)):
            who = _resolve(m.group(1), parse, named, japanese=not m.group(0).isascii())
            if who is None or who == responder:
                continue
            suggest = suggest or who
            text = text[: m.start()] + " " * (m.end() - m.start()) + text[m.end() :]
            # "Ask Yui, it's hers": the pronoun points back to the person deferred to.
            text = _BACK_PRONOUN.sub(f" {m.group(1)}'s ", text)
            text = _BACK_DETERMINER.sub(f"\\1 {m.group(1)}'s", text)
            text = _JA_BACK_PRONOUN.sub(f"{m.group(1)}の", text)
            structured = True
    # Hand-overs: the part says whose it is now.
    for pattern, role in _TRANSFERS:
        hand = pattern.search(text)
        if hand is None:
            continue
        m = hand
        if role == "me":
            owner_phrase = "mine"
        elif role == "giver":
            giver = m.group("giver") or ""
            if giver.lower() in ("i", "we"):
                owner_phrase = "mine"
            elif giver.lower() in _THIRD_PERSON:
                owner_phrase = f"{named[0]}'s" if len(named) == 1 else ""
            else:
                owner_phrase = f"{giver}'s" if giver else ""
        else:
            owner_phrase = f"{m.group('to')}'s"
            if m.group("to").lower() in ("me", "myself"):
                owner_phrase = "mine"
        if not owner_phrase:
            continue
        end = re.compile(r"[.!?;。！？]|$").search(text, m.end())
        tail = text[end.start() :] if end else ""
        text = f"{text[: m.start()]} now it's {owner_phrase} {tail}"
        structured = True
        break
    text = _BORROWER.sub(" ", text)
    # "brought it back from her mum's place": a possessive of a place says where, not whose.
    text = _PLACE.sub(" ", text)
    if _OTHER_THING.search(text):
        structured = True
    tensed = bool(_PAST.search(text) and (_PRESENT.search(text) or _CLAIM.search(text)))
    parts = _parts(text, by_clause=tensed)
    if len(parts) > 1 or any(p[0] for p in parts):
        structured = True
    if not structured:
        return parse(text)
    read_parts = [_Part(t, marker, parse(_OTHER_THING.sub(" ", t))) for marker, t in parts]
    chosen = _choose(read_parts, parse)
    if suggest is not None:
        chosen = replace(chosen, suggest=suggest)
    return chosen


def lead_not_claim(reading: Interpretation, text: str, responder: str | None) -> Interpretation:
    """ "I don't know, maybe Mei": a bare name after "I don't know" is a lead, not a claim.

    When the answer says the person does not know and names its one owner only bare (no
    possessive, no "belongs", "uses", ...), the reading is ``unknown`` with that owner as the
    suggested responder (or none if it is the responder).
    """
    owner = reading.owner
    if owner == UNKNOWN or "+" in owner or not _UNSURE.search(text):
        return reading
    folded = _plain(text)
    name = re.escape(_plain(owner))
    if not re.search(rf"(?<![\w]){name}(?![\w])", folded):
        return reading
    if re.search(rf"(?<![\w]){name}(?:'s|s'|s\b|の|的)", folded) or _CUE.search(folded):
        return reading
    suggest = owner if owner != responder else None
    return Interpretation(UNKNOWN, 0.0, f"unsure, names {owner!r} only as a lead", suggest=suggest)


_UNSURE = re.compile(
    r"\bno\s+idea\b|\bdon'?t\s+know\b|\bdo\s+not\s+know\b|\bnot\s+sure\b|\bidk\b"
    r"|\bdunno\b|\bno\s+clue\b|わから|分から|知らない",
    re.IGNORECASE,
)
_CUE = re.compile(
    r"\b(?:belongs?|owns?|owned|uses?|used|bought|got|has|his|hers|mine|theirs)\b|使|持|買"
)


def _plain(text: str) -> str:
    import unicodedata

    decomposed = unicodedata.normalize("NFKD", text.casefold())
    return "".join(ch for ch in decomposed if not unicodedata.combining(ch))


def _parts(text: str, by_clause: bool = False) -> list[tuple[str, str]]:
    """(marker, text) pieces: the text before the first marker, then each marker's part. A
    concession's part ends at the next comma or full stop; with ``by_clause`` (an answer
    about past and present owners) every clause is a part."""
    out: list[tuple[str, str]] = []
    pos, marker = 0, ""
    for m in _MARKERS.finditer(text):
        out.append((marker, text[pos : m.start()]))
        marker = m.lastgroup or ""
        pos = m.end()
    out.append((marker, text[pos:]))
    split: list[tuple[str, str]] = []
    for marker, piece in out:
        if marker == "concession":
            pieces = re.split(r"[,.;。，、]", piece, maxsplit=1)
            if len(pieces) == 2:
                split.append((marker, pieces[0]))
                split.append(("", pieces[1]))
                continue
        split.append((marker, piece))
    if by_clause:
        split = [
            (marker if i == 0 else "", clause)
            for marker, piece in split
            for i, clause in enumerate(re.split(r"[,.;!?。，、！？]|けど", piece))
        ]
    return [(m, t) for m, t in split if t.strip()]


def _choose(parts: Sequence[_Part], parse: Callable[[str], Interpretation]) -> Interpretation:
    kept = [p for p in parts if p.marker != "concession"]
    claims = [p for p in kept if p.claims]
    if not claims:
        whole = parse(" , ".join(p.text for p in kept)) if kept else parse("")
        return whole
    if any(not p.past for p in claims):
        claims = [p for p in claims if not p.past]
    if any(not p.use_only for p in claims):
        claims = [p for p in claims if not p.use_only]
    readings = {(p.reading.owner, p.reading.members) for p in claims}
    if len(readings) == 1:
        best = max(claims, key=lambda p: p.reading.confidence)
        factor = 1.0 if len(kept) == len(claims) == 1 else STRUCTURE_FACTOR
        return _scaled(best.reading, factor)
    last = claims[-1]
    return _scaled(last.reading, STRUCTURE_FACTOR, "last word: ")


def _scaled(reading: Interpretation, factor: float, prefix: str = "") -> Interpretation:
    if reading.owner == UNKNOWN:
        return replace(reading, reason=prefix + reading.reason)
    return replace(reading, confidence=reading.confidence * factor, reason=prefix + reading.reason)
