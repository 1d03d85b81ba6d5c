# Instructions over src/actowl/data/scenes/example-small-house.yaml with every ground-truth
# answer told to the learner. `object` is the expected referent (null: a clarification is
# expected, and `options` lists the objects the clarification must name).
# Ownership: hanako: cup-1 book-1 bag-1 (red, bedroom); jiro: cup-2 book-2 ball-1 (green,
# living room); taro: cup-3 laptop-1 glasses-1 (blue/black, north bay); shared: bottle-1
# clock-1 plant-1 (kitchen). Relations: hanako {father: taro, brother: jiro},
# jiro {father: taro, sister: hanako}, taro {daughter: hanako, son: jiro}.
- {speaker: hanako, text: "bring me my cup", object: cup-1}
- {speaker: jiro, text: "bring me my cup", object: cup-2}
- {speaker: taro, text: "bring me my cup", object: cup-3}
- {speaker: hanako, text: "Bring me my cup, please.", object: cup-1}
- {speaker: hanako, text: "where is my mug", object: cup-1}
- {speaker: jiro, text: "fetch my mug", object: cup-2}
- {speaker: hanako, text: "bring me my cups", object: cup-1}
- {speaker: hanako, text: "bring me my book", object: book-1}
- {speaker: jiro, text: "bring me my book", object: book-2}
- {speaker: hanako, text: "get my bag", object: bag-1}
- {speaker: hanako, text: "get my backpack", object: bag-1}
- {speaker: hanako, text: "where's my rucksack?", object: bag-1}
- {speaker: jiro, text: "bring me my ball", object: ball-1}
- {speaker: taro, text: "bring me my laptop", object: laptop-1}
- {speaker: taro, text: "bring me my computer", object: laptop-1}
- {speaker: taro, text: "where are my glasses", object: glasses-1}
- {speaker: taro, text: "I need my specs", object: glasses-1}
- {speaker: hanako, text: "bring me Taro's cup", object: cup-3}
- {speaker: hanako, text: "bring me Jiro's book", object: book-2}
- {speaker: taro, text: "give this to Hanako's bag", object: bag-1}
- {speaker: jiro, text: "bring Taro's laptop", object: laptop-1}
- {speaker: jiro, text: "bring me Hanko's book", object: book-1}
- {speaker: jiro, text: "bring me Taros glasses", object: glasses-1}
- {speaker: hanako, text: "bring me my father's cup", object: cup-3}
- {speaker: hanako, text: "bring me my dad's laptop", object: laptop-1}
- {speaker: hanako, text: "bring me my brother's ball", object: ball-1}
- {speaker: jiro, text: "bring me my sister's book", object: book-1}
- {speaker: jiro, text: "bring me my sis's mug", object: cup-1}
- {speaker: taro, text: "bring me my daughter's backpack", object: bag-1}
- {speaker: taro, text: "bring me my son's cup", object: cup-2}
- {speaker: taro, text: "bring me the shared bottle", object: bottle-1}
- {speaker: hanako, text: "bring me our clock", object: clock-1}
- {speaker: jiro, text: "water the family's plant", object: plant-1}
- {speaker: taro, text: "bring me the red cup", object: cup-1}
- {speaker: taro, text: "bring me the green cup", object: cup-2}
- {speaker: hanako, text: "bring me the blue mug", object: cup-3}
- {speaker: hanako, text: "my red cup", object: cup-1}
- {speaker: taro, text: "the book by the sofa", object: book-2}
- {speaker: taro, text: "the cup in the bedroom", object: cup-1}
- {speaker: taro, text: "the cup on the balcony table", object: cup-3}
- {speaker: jiro, text: "bring me the bottle", object: bottle-1}
- {speaker: taro, text: "bring me the laptop", object: laptop-1}
# ambiguous: a clarification naming the candidates
- {speaker: taro, text: "bring me the cup", object: null, options: [cup-1, cup-2, cup-3]}
- {speaker: hanako, text: "bring me a book", object: null, options: [book-1, book-2]}
- {speaker: hanako, text: "get the mugs", object: null, options: [cup-1, cup-2, cup-3]}
- {speaker: jiro, text: "bring me my things", object: null}
- {speaker: hanako, text: "bring me my uncle's cup", object: null}
- {speaker: hanako, text: "bring me Jiro's laptop", object: null}
# no such object
- {speaker: taro, text: "bring me the yellow umbrella", object: null}
