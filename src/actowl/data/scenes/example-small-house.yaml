# A small example household in the Gazebo small house (rooms from small_house.json).
# Three owners; each owner's things share a colour and sit in one area; the kitchen
# holds shared things. Used by the quick-start and the tests.
name: example-small-house
environment: household
owners: [taro, hanako, jiro]
relations:
  hanako: {father: taro, brother: jiro}
  jiro: {father: taro, sister: hanako}
  taro: {daughter: hanako, son: jiro}
areas:
  - {name: bedroom, box: [-9.3, -5.5, -2.7, 3.1]}
  - {name: living_room, box: [-2.3, -5.5, 4.67, 3.3]}
  - {name: north_bay, box: [-2.3, 3.3, 4.67, 5.5]}
  - {name: kitchen, box: [4.87, -5.5, 9.3, 3.1]}
furniture:
  - {name: reading desk, category: Desk, x: -8.987, y: 2.057, area: bedroom}
  - {name: bed, category: Bed, x: -6.165, y: 2.031, area: bedroom}
  - {name: sofa, category: Sofa, x: 0.331, y: -1.903, area: living_room}
  - {name: coffee table, category: Coffee Table, x: 1.512, y: -1.733, area: living_room}
  - {name: balcony table, category: Table, x: -0.556, y: 4.111, area: north_bay}
  - {name: dining table, category: Dining Table, x: 6.553, y: 0.951, area: kitchen}
  - {name: refrigerator, category: Refrigerator, x: 8.703, y: -1.032, area: kitchen}
model:
  concepts: 4
  position_components: 4
  weights: {position: 1.0, attribute: 1.0, answer: 5.0}
objects:
  - {id: cup-1, class: Cup, x: -8.8, y: 2.2, color: red, size: small, shape: round, area: bedroom, owner: hanako}
  - {id: book-1, class: Book, x: -6.0, y: 2.6, color: red, size: medium, shape: square, area: bedroom, owner: hanako}
  - {id: bag-1, class: Backpack, x: -7.5, y: 1.6, color: red, size: large, shape: square, area: bedroom, owner: hanako}
  - {id: cup-2, class: Cup, x: 1.4, y: -1.6, color: green, size: small, shape: round, area: living_room, owner: jiro}
  - {id: book-2, class: Book, x: 0.4, y: -1.7, color: green, size: medium, shape: square, area: living_room, owner: jiro}
  - {id: ball-1, class: Ball, x: 2.5, y: -0.9, color: green, size: medium, shape: round, area: living_room, owner: jiro}
  - {id: cup-3, class: Cup, x: -0.5, y: 4.2, color: blue, size: small, shape: round, area: north_bay, owner: taro}
  - {id: laptop-1, class: Laptop, x: -0.7, y: 4.0, color: black, size: medium, shape: square, area: north_bay, owner: taro}
  - {id: glasses-1, class: Glasses, x: -0.3, y: 4.3, color: blue, size: small, shape: square, area: north_bay, owner: taro}
  - {id: bottle-1, class: Bottle, x: 6.4, y: 1.0, color: white, size: medium, shape: round, area: kitchen, owner: shared}
  - {id: clock-1, class: Clock, x: 7.9, y: 3.0, color: white, size: medium, shape: round, area: kitchen, owner: shared}
  - {id: plant-1, class: Potted Plant, x: 8.5, y: -0.5, color: green, size: large, shape: round, area: kitchen, owner: shared}
