# Experiment 2 of the paper: ownership learning in a more complex simulated household.
#
# What the paper states (Section "Experiment 2", Conditions and Results):
#   - the same Gazebo small house as Experiment 1; 3 users, 20 objects, each with a label;
#   - owned and shared objects, classes with several instances and with one instance;
#   - most objects of a user share a consistent colour, a subset is "intentionally assigned
#     inconsistent color patterns to introduce contradictory cues for ownership";
#   - 10 classes, so the attribute vector is 10 + 6 + 3 + 3 = 22-D;
#   - all other settings as in Experiment 1: L = 4, K = 4, i_n fixed, omega_answer = 5.0;
#   - the class "Box" is owned but the LLM classified it as shared, so ActOwL never asks about
#     the boxes and falls behind No-LLM.
# What had to be decided (the layout figure is blank):
#   - users, relations, the 4 areas and the owners' colours as in exp1-small-house.yaml
#     (hanako red / bedroom sleeping_area, jiro yellow / living_room, taro blue /
#     living_room_north_bay, shared things in the kitchen); every object within 1 m of a real
#     furniture item of data/small_house.json;
#   - 5 objects per owner and 5 shared objects;
#   - 3 boxes, one per owner, in the owner's area (so position says "owned" while the class
#     commonsense says "shared");
#   - 4 owned objects carry another owner's colour (the contradicting cues):
#     glasses-1 (hanako's, blue = taro's), cup-2 (jiro's, blue = taro's),
#     box-2 (jiro's, red = hanako's), book-3 (taro's, yellow = jiro's);
#   - one shared object, trash-bin-can-2, is the real trash bin of the living room (jiro's
#     area), so position alone does not separate shared from owned either;
#   - classes (10): owned Cup x3, Book x3, Box x3, Glasses x2, Laptop x2, Pillow, Backpack;
#     shared Clock, Potted Plant x2, Trash bin Can x2;
#   - sizes and shapes by class, the table of actowl.generate.
name: exp2-small-house
environment: household
owners: [taro, hanako, jiro]
relations:
  taro: {daughter: hanako, son: jiro}
  hanako: {father: taro, brother: jiro}
  jiro: {father: taro, sister: hanako}
areas:
  - {name: sleeping_area, box: [-9.3, -1.5, -2.7, 3.1]}
  - {name: living_room, box: [-2.3, -5.5, 4.67, 3.3]}
  - {name: living_room_north_bay, box: [-2.3, 3.3, 4.67, 5.5]}
  - {name: kitchen, box: [4.87, -5.5, 9.3, 3.1]}
furniture:
  - {name: reading desk, category: Desk, x: -8.987, y: 2.057, area: sleeping_area}
  - {name: nightstand, category: Nightstand, x: -7.726, y: 2.86, area: sleeping_area}
  - {name: bed, category: Bed, x: -6.165, y: 2.031, area: sleeping_area}
  - {name: east nightstand, category: Nightstand, x: -4.407, y: 2.86, area: sleeping_area}
  - {name: sofa, category: Sofa, x: 0.331, y: -1.903, area: living_room}
  - {name: coffee table, category: Coffee Table, x: 1.512, y: -1.733, area: living_room}
  - {name: living-room trash bin, category: Trash bin Can, x: 2.36, y: -0.796, area: living_room}
  - {name: balcony table, category: Table, x: -0.556, y: 4.111, area: living_room_north_bay}
  - {name: balcony chair, category: Chair, x: 0.325, y: 4.104, area: living_room_north_bay}
  - {name: dining table, category: Dining Table, x: 6.553, y: 0.951, area: kitchen}
  - {name: refrigerator, category: Refrigerator, x: 8.703, y: -1.032, area: kitchen}
  - {name: kitchen cabinet, category: Kitchen Cabinet, x: 8.002, y: -3.837, area: kitchen}
  - {name: picture frame, category: Picture Frame, x: 7.937, y: 3.08, area: kitchen}
model:
  concepts: 4
  position_components: 4
  weights: {position: 1.0, attribute: 1.0, answer: 5.0}
objects:
  # hanako (red): reading desk, nightstands, bed; glasses-1 is blue (taro's colour)
  - {id: cup-1, class: Cup, x: -8.9, y: 2.15, color: red, size: small, shape: round, area: sleeping_area, owner: hanako}
  - {id: book-1, class: Book, x: -9.05, y: 1.9, color: red, size: medium, shape: square, area: sleeping_area, owner: hanako}
  - {id: pillow-1, class: Pillow, x: -6.15, y: 2.75, color: red, size: medium, shape: square, area: sleeping_area, owner: hanako}
  - {id: box-1, class: Box, x: -4.4, y: 2.45, color: red, size: medium, shape: square, area: sleeping_area, owner: hanako}
  - {id: glasses-1, class: Glasses, x: -7.75, y: 2.85, color: blue, size: small, shape: round, area: sleeping_area, owner: hanako}
  # jiro (yellow): coffee table and sofa; cup-2 is blue (taro's), box-2 red (hanako's)
  - {id: cup-2, class: Cup, x: 1.4, y: -1.7, color: blue, size: small, shape: round, area: living_room, owner: jiro}
  - {id: book-2, class: Book, x: 1.65, y: -1.6, color: yellow, size: medium, shape: square, area: living_room, owner: jiro}
  - {id: backpack-1, class: Backpack, x: 0.25, y: -1.85, color: yellow, size: large, shape: square, area: living_room, owner: jiro}
  - {id: laptop-1, class: Laptop, x: 1.55, y: -1.95, color: yellow, size: medium, shape: square, area: living_room, owner: jiro}
  - {id: box-2, class: Box, x: -0.5, y: -1.9, color: red, size: medium, shape: square, area: living_room, owner: jiro}
  # taro (blue): balcony table and chair of the north bay; book-3 is yellow (jiro's)
  - {id: cup-3, class: Cup, x: -0.45, y: 4.2, color: blue, size: small, shape: round, area: living_room_north_bay, owner: taro}
  - {id: book-3, class: Book, x: -0.65, y: 3.98, color: yellow, size: medium, shape: square, area: living_room_north_bay, owner: taro}
  - {id: laptop-2, class: Laptop, x: -0.7, y: 4.2, color: blue, size: medium, shape: square, area: living_room_north_bay, owner: taro}
  - {id: glasses-2, class: Glasses, x: -0.3, y: 4.05, color: blue, size: small, shape: round, area: living_room_north_bay, owner: taro}
  - {id: box-3, class: Box, x: 0.7, y: 4.0, color: blue, size: medium, shape: square, area: living_room_north_bay, owner: taro}
  # shared: kitchen, plus the living room's trash bin
  - {id: clock-1, class: Clock, x: 7.9, y: 2.95, color: white, size: medium, shape: round, area: kitchen, owner: shared}
  - {id: potted-plant-1, class: Potted Plant, x: 5.7, y: 0.95, color: green, size: large, shape: round, area: kitchen, owner: shared}
  - {id: potted-plant-2, class: Potted Plant, x: 8.3, y: -0.3, color: green, size: large, shape: round, area: kitchen, owner: shared}
  - {id: trash-bin-can-1, class: Trash bin Can, x: 7.6, y: -3.3, color: black, size: medium, shape: round, area: kitchen, owner: shared}
  - {id: trash-bin-can-2, class: Trash bin Can, x: 2.36, y: -0.8, color: white, size: medium, shape: round, area: living_room, owner: shared}
