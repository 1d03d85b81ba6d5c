"""Chat prompts for an LLM backend: the paper's Prompts 1-3, plus the LLM-only prediction.

Each builder returns the ``messages`` list of an OpenAI-style chat request (one system line
with the robot's role, one user message with the task). The prompts keep the paper's inputs
and structure (role line, task, object list, answer format) in their own words:

* :func:`classification_messages` — Prompt 1: which classes are owned in this environment;
  the reply format is ``Owned_object = [...]``.
* :func:`question_messages` — Prompt 2: one brief question about a target object, given the
  other objects and the owners known so far; no coordinates.
* :func:`understanding_messages` — Prompt 3: which user (or ``Shared``) an answer names,
  given the question, the user list and who is answering; the reply format is
  ``answer_output = "name"``.
* :func:`prediction_messages` — LLM-only: every object's owner from the object list and the
  answers so far; the reply format is one ``id = owner`` line per object.

Builders are pure functions of their inputs, so the same request gives the same cache key.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence

from actowl.scenes.scene import SHARED, Scene, SceneObject

Message = dict[str, str]

#: The environment sentence of Prompt 1 for the two environments the paper uses; any other
#: environment string is quoted as written.
ENVIRONMENT_PHRASES: dict[str, str] = {
    "household": "The environment is a family household.",
    "laboratory": (
        "The environment is a university laboratory: each student has his or her own desk in "
        "one room, and there is a shared space for meetings."
    ),
}

_ROLE = {
    "household": "You are a capable household robot.",
    "laboratory": "You are a capable robot working in a university laboratory.",
}

#: The label an LLM is asked to use for shared objects (Prompt 3 writes it capitalised).
SHARED_LABEL = "Shared"


def role_line(environment: str) -> str:
    """The system message: who the model plays, by environment."""
    return _ROLE.get(environment.strip().lower(), "You are a capable service robot.")


def environment_phrase(environment: str) -> str:
    """The sentence that places Prompt 1 in its environment.

    ``household`` and ``laboratory`` give the paper's wording; anything else is used as a
    short description ("The environment is <environment>.").
    """
    key = environment.strip().lower()
    if key in ENVIRONMENT_PHRASES:
        return ENVIRONMENT_PHRASES[key]
    return f"The environment is {environment.strip().rstrip('.')}."


def _messages(environment: str, task: str) -> list[Message]:
    return [
        {"role": "system", "content": role_line(environment)},
        {"role": "user", "content": task},
    ]


# ------------------------------------------------------------------------------------
# Prompt 1: owned or shared
# ------------------------------------------------------------------------------------
def classification_messages(classes: Sequence[str], environment: str) -> list[Message]:
    """Prompt 1: ask which object classes are personal property in this environment.

    Parameters
    ----------
    classes : sequence of str
        The class names present in the scene, in scene order.
    environment : str
        ``household``, ``laboratory`` or a short phrase.

    Returns
    -------
    list of dict
        Chat messages; the expected reply is ``Owned_object = [class, class, ...]``.
    """
    listing = ", ".join(classes)
    task = "\n".join(
        [
            "Sort the objects listed below into those that usually belong to one person "
            '("owned") and those that the people here use together ("shared").',
            "Think it through step by step, but write only the final answer.",
            "",
            "Objects observed in the environment:",
            f"existing_object = [{listing}]",
            "",
            environment_phrase(environment),
            "",
            "Output only the objects that are someone's personal property, using the class "
            "names exactly as written above.",
            "Do not output anything except the answer line.",
            "",
            "Example: for the list [book, pen, desk, window] the answer is",
            "Owned_object = [book, pen]",
        ]
    )
    return _messages(environment, task)


# ------------------------------------------------------------------------------------
# Prompt 2: the question
# ------------------------------------------------------------------------------------
def describe_object(obj: SceneObject) -> str:
    """Class and attributes in words: ``Cup (red, small, round)``."""
    attributes = [a for a in (obj.color, obj.size, obj.shape) if a]
    return f"{obj.class_} ({', '.join(attributes)})" if attributes else obj.class_


def place_of(scene: Scene, obj: SceneObject, radius: float = 1.5) -> str:
    """Where an object is, in words: the nearest furniture within ``radius`` metres and the area,
    named as a person says them (:func:`actowl.language.rules.plain_place`: no numbers, no bays).

    Returns an empty string when the scene has neither.
    """
    parts: list[str] = []
    best = None
    for item in scene.furniture:
        d = math.hypot(item.x - obj.x, item.y - obj.y)
        if d <= radius and (best is None or d < best[0]):
            best = (d, item.name)
    from actowl.language.rules import plain_place

    furniture = "" if best is None else plain_place(best[1])
    if furniture:
        parts.append(f"near the {furniture}")
    area = scene.area_of(obj)
    area_name = "" if area is None else plain_place(area.name)
    if area_name and area_name != furniture:
        parts.append(f"in the {area_name}")
    return " ".join(parts)


def object_row(scene: Scene, obj: SceneObject, owner: str | None) -> str:
    """One line of an object list: class, attributes, point, place and observed user."""
    observed = _label(owner) if owner else "unknown"
    place = place_of(scene, obj)
    where = f", {place}" if place else ""
    return f"- {describe_object(obj)}, point ({obj.x:.2f}, {obj.y:.2f}){where}, observed user: {observed}"


def _label(owner: str) -> str:
    return SHARED_LABEL if owner == SHARED else owner


def question_messages(scene: Scene, target: str, known_owners: Mapping[str, str]) -> list[Message]:
    """Prompt 2: ask for one brief, natural question about the owner of ``target``.

    Parameters
    ----------
    scene : Scene
    target : str
        The id of the object to ask about.
    known_owners : mapping of object id -> owner name or ``"shared"``
        Answers so far (and objects pre-classified as shared).

    Returns
    -------
    list of dict
        Chat messages; the expected reply is the question alone, without coordinates.
    """
    obj = scene.object(target)
    others = [object_row(scene, o, known_owners.get(o.id)) for o in scene.objects if o.id != target]
    task = "\n".join(
        [
            "Write one question that asks who owns the object in question.",
            "Below are the other objects observed here. Similar objects placed close together, "
            "or objects next to one whose owner is known, often have the same owner.",
            'Do not just ask "Whose is this?": mention a few details of the object (its colour, '
            "size, shape, or what it is near) so that the listener knows which one you mean.",
            "",
            "Each object is written as: class (colour, size, shape), point (x, y), place, "
            'observed user (its owner, or "unknown").',
            "",
            "Other objects:",
            *(others or ["- none"]),
            "",
            "Object in question:",
            object_row(scene, obj, None),
            "",
            "Write only the question. Keep it brief. No coordinates or numbers in the question.",
        ]
    )
    return _messages(scene.environment, task)


# ------------------------------------------------------------------------------------
# Prompt 3: understanding the answer
# ------------------------------------------------------------------------------------
def _relations_lines(relations: Mapping[str, Mapping[str, str]]) -> list[str]:
    lines = []
    for who, rel in relations.items():
        for word, other in rel.items():
            lines.append(f"- {who}'s {word} is {other}")
    return lines


def understanding_messages(
    question: str,
    answer_text: str,
    responder: str | None,
    owners: Sequence[str],
    relations: Mapping[str, Mapping[str, str]],
    environment: str = "household",
    groups: Sequence[str] = (),
    aliases: Mapping[str, Sequence[str]] | None = None,
) -> list[Message]:
    """Prompt 3: ask whose object the answer names (a user from the list, or ``Shared``).

    With ``groups`` (labels such as ``taro+hanako``) the prompt also lists them as possible
    answers; with ``aliases`` (``{user: [other names]}``) it lists the other names of the
    users. One line beyond the paper's prompt is always there: an answer that names the owner
    only through a relation nobody listed ("my dad") is answered
    ``answer_output = "relation: <word> of <user>"``.

    Parameters
    ----------
    question : str
        The question the robot asked.
    answer_text : str
        The user's free-text answer.
    responder : str or None
        The user who answered ("mine" means this user); ``None`` when not known.
    owners : sequence of str
        The user list.
    relations : mapping
        ``{user: {relation word: other user}}``, e.g. ``{"hanako": {"father": "taro"}}``.
    environment : str
        Only picks the role line.

    Returns
    -------
    list of dict
        Chat messages; the expected reply is ``answer_output = "<name>"``.
    """
    user_list = "[" + ", ".join(f'"{o}"' for o in owners) + "]"
    rel_lines = _relations_lines(relations)
    task = "\n".join(
        [
            "You asked a user this question about who owns an object:",
            f'Question: "{question}"',
            "The user answered:",
            f'Answer: "{answer_text}"',
            "",
            "Work out from the answer who owns the object. If the answer says that several "
            f'people use it together rather than one person, the owner is "{SHARED_LABEL}".',
            "",
            f"user_list = {user_list}",
            f'Responding user: "{responder if responder else "unknown"}" '
            '(so "mine" or "my ..." means this user).',
            *(["Relations between the users:", *rel_lines] if rel_lines else []),
            *(
                [
                    "Groups of users who own things together (answer with the group when the "
                    "answer names exactly its members): " + ", ".join(f'"{g}"' for g in groups)
                ]
                if groups
                else []
            ),
            *(
                [
                    "Other names the users go by (answer with the name in user_list): "
                    + "; ".join(
                        f"{who}: " + ", ".join(f'"{a}"' for a in names)
                        for who, names in aliases.items()
                        if names
                    )
                ]
                if aliases
                else []
            ),
            "",
            "Answers may contain typos: then choose the closest name in the user list.",
            *STRUCTURE_LINES,
            "If the answer names the owner only through a relation that is not listed (such as "
            '"my dad" when no dad is listed), reply answer_output = "relation: <the relation '
            'word> of <the user whose relation it is>" instead.',
            "Reply with exactly one line in this form and nothing else:",
            'answer_output = "<a name from user_list, or Shared>"',
        ]
    )
    return _messages(environment, task)


#: How to read a story (the rules backend's structure layer, docs/language.md), for Prompt 3.
STRUCTURE_LINES: tuple[str, ...] = (
    'Read the answer\'s structure: after a correction ("no wait", "scratch that", '
    '"actually") the corrected owner counts; of "X uses it, but it is Y\'s" and "it is Y\'s, '
    'although X uses it" the owner is Y (use is not ownership); after "it used to be X\'s" '
    'the owner now counts; "X gave / handed down / sold it to Y" and "bought it for Y" '
    'make Y the owner, "borrowed it from Y" and "lent it to Y" keep the lender.',
    '"mine" in any language (meins, mío, à moi, 我的, 私の, 제 거) is the responding user; a word '
    "of another language that resembles a name (meins, mía, mais, não) is not that name.",
    'If the person only points to someone else who would know ("ask Mei", "Sota would '
    'know"), reply answer_output = "ask: <that user>"; if it names the owner and also says '
    'to ask someone to be sure, reply answer_output = "<the owner>; ask: <that user>".',
)


# ------------------------------------------------------------------------------------
# LLM-only: predict every owner
# ------------------------------------------------------------------------------------
def prediction_messages(scene: Scene, answers: Mapping[str, str]) -> list[Message]:
    """LLM-only baseline: ask for every object's owner from the object list and the answers.

    Parameters
    ----------
    scene : Scene
    answers : mapping of object id -> owner name or ``"shared"``
        What the users have said so far.

    Returns
    -------
    list of dict
        Chat messages; the expected reply is one ``<id> = <owner>`` line per object.
    """
    user_list = ", ".join(scene.owners)
    rows = []
    for obj in scene.objects:
        owner = answers.get(obj.id)
        rows.append(f"{obj.id}: {object_row(scene, obj, owner)[2:]}")
    task = "\n".join(
        [
            "Predict who owns each object observed here.",
            environment_phrase(scene.environment),
            f"The users are: {user_list}. An object that everyone uses is {SHARED_LABEL}.",
            "Objects whose observed user is known keep that owner. For the others, use "
            "commonsense and the known owners of similar or nearby objects.",
            "",
            "Objects (id: class (colour, size, shape), point, place, observed user):",
            *rows,
            "",
            "Reply with one line per object, in this form, and nothing else:",
            f"<id> = <a user's name, or {SHARED_LABEL}>",
        ]
    )
    return _messages(scene.environment, task)
