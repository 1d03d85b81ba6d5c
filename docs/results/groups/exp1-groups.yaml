name: exp1-small-house-groups
environment: household
owners: [taro, hanako, jiro]
relations:
  taro: {daughter: hanako, son: jiro}
  hanako: {father: taro, brother: jiro}
  jiro: {father: taro, sister: hanako}
areas:
- name: sleeping_area
  box: [-9.3, -1.5, -2.7, 3.1]
- name: living_room
  box: [-2.3, -5.5, 4.67, 3.3]
- name: living_room_north_bay
  box: [-2.3, 3.3, 4.67, 5.5]
- name: kitchen
  box: [4.87, -5.5, 9.3, 3.1]
furniture:
- {name: reading desk, category: Desk, x: -8.987, y: 2.057, area: sleeping_area}
- {name: nightstand, category: Nightstand, x: -7.726, y: 2.86, area: sleeping_area}
- {name: bed, category: Bed, x: -6.165, y: 2.031, area: sleeping_area}
- {name: sofa, category: Sofa, x: 0.331, y: -1.903, area: living_room}
- {name: coffee table, category: Coffee Table, x: 1.512, y: -1.733, area: living_room}
- {name: balcony table, category: Table, x: -0.556, y: 4.111, area: living_room_north_bay}
- {name: dining table, category: Dining Table, x: 6.553, y: 0.951, area: kitchen}
- {name: kitchen cabinet, category: Kitchen Cabinet, x: 8.002, y: -3.837, area: kitchen}
- {name: picture frame, category: Picture Frame, x: 7.937, y: 3.08, area: kitchen}
model:
  concepts: 5
  position_components: 4
  weights: {position: 1.0, attribute: 1.0, answer: 5.0}
objects:
- {id: cup-1, class: Cup, x: -8.95, y: 2.2, color: red, size: small, shape: round, area: sleeping_area, owner: hanako}
- id: book-1
  class: Book
  x: -7.7
  y: 2.85
  color: red
  size: medium
  shape: square
  area: sleeping_area
  owner: [hanako, jiro]
- {id: pillow-1, class: Pillow, x: -6.2, y: 2.7, color: red, size: medium, shape: square, area: sleeping_area, owner: hanako}
- {id: cup-2, class: Cup, x: 1.45, y: -1.65, color: yellow, size: small, shape: round, area: living_room, owner: jiro}
- id: book-2
  class: Book
  x: 1.7
  y: -1.85
  color: yellow
  size: medium
  shape: square
  area: living_room
  owner: [hanako, jiro]
- {id: backpack-1, class: Backpack, x: 0.4, y: -1.95, color: yellow, size: large, shape: square, area: living_room, owner: jiro}
- {id: cup-3, class: Cup, x: -0.45, y: 4.2, color: blue, size: small, shape: round, area: living_room_north_bay, owner: taro}
- {id: laptop-1, class: Laptop, x: -0.7, y: 4.05, color: blue, size: medium, shape: square, area: living_room_north_bay, owner: taro}
- {id: glasses-1, class: Glasses, x: -0.3, y: 4.0, color: blue, size: small, shape: round, area: living_room_north_bay, owner: taro}
- {id: clock-1, class: Clock, x: 7.9, y: 2.95, color: white, size: medium, shape: round, area: kitchen, owner: shared}
- {id: potted-plant-1, class: Potted Plant, x: 5.7, y: 0.95, color: green, size: large, shape: round, area: kitchen, owner: shared}
- {id: trash-bin-can-1, class: Trash bin Can, x: 7.6, y: -3.3, color: black, size: medium, shape: round, area: kitchen, owner: shared}
groups:
- [hanako, jiro]
