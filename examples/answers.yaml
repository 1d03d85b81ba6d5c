# Answers for `actowl ownership example-small-house --answers examples/answers.yaml --json`.
# A list; each item is either structured (an owner's name or `shared`) or free text with who
# said it (understood by the language backend, as `actowl interpret` does).
- {object: cup-1, answer: hanako}
- {object: clock-1, answer: shared}
- {object: laptop-1, text: "it's my father's", responder: hanako}
- {object: book-2, text: "that one is mine", responder: jiro}
