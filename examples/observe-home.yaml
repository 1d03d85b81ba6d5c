name: observed-home
environment: household
owners: [taro, hanako, jiro]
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
- {name: bed, category: Bed, x: -6.165, y: 2.031, area: sleeping_area}
- {name: nightstand, category: Nightstand, x: -7.726, y: 2.86, area: sleeping_area}
- {name: nightstand 2, category: Nightstand, x: -4.407, y: 2.86, area: sleeping_area}
- {name: shelf, category: Shelf, x: 2.779, y: -5.393, area: living_room}
- {name: chair, category: Chair, x: 7.115, y: 0.209, area: kitchen}
- {name: chair 2, category: Chair, x: 6.255, y: 0.219, area: kitchen}
- {name: chair 3, category: Chair, x: 6.067, y: 1.681, area: kitchen}
- {name: chair 4, category: Chair, x: 7.003, y: 1.671, area: kitchen}
- {name: chair 5, category: Chair, x: -8.271, y: 1.917, area: sleeping_area}
- {name: chair 6, category: Chair, x: -1.381, y: 4.104, area: living_room_north_bay}
- {name: chair 7, category: Chair, x: 0.325, y: 4.104, area: living_room_north_bay}
- {name: coffee table, category: Coffee Table, x: 1.512, y: -1.733, area: living_room}
- {name: stove, category: Stove, x: 9.038, y: -3.351, area: kitchen}
- {name: dining table, category: Dining Table, x: 6.553, y: 0.951, area: kitchen}
- {name: desk, category: Desk, x: -8.987, y: 2.057, area: sleeping_area}
- {name: table, category: Table, x: -0.556, y: 4.111, area: living_room_north_bay}
- {name: kitchen cabinet, category: Kitchen Cabinet, x: 8.002, y: -3.837, area: kitchen}
- {name: refrigerator, category: Refrigerator, x: 8.703, y: -1.032, area: kitchen}
- {name: shelf 2, category: Shelf, x: 4.298, y: -5.174, area: living_room}
- {name: sofa, category: Sofa, x: 0.331, y: -1.903, area: living_room}
- {name: monitor/tv, category: Monitor/TV, x: 0.824, y: -5.383, area: living_room}
- {name: monitor/tv 2, category: Monitor/TV, x: -6.197, y: -1.389, area: sleeping_area}
- {name: tv cabinet, category: TV Cabinet, x: 0.63, y: -5.184, area: living_room}
- {name: wardrobe, category: Wardrobe, x: -3.147, y: 2.476, area: sleeping_area}
model:
  concepts: 4
  position_components: 4
  weights: {position: 1.0, attribute: 1.0, answer: 5.0}
objects:
- {id: cup-1, class: Cup, x: -7.78, y: 0.1, color: blue, size: small, shape: round, area: sleeping_area, owner: taro}
- {id: potted-plant-1, class: Potted Plant, x: 5.499, y: 1.559, color: green, size: large, shape: round, area: kitchen, owner: shared}
- {id: smartphone-1, class: Smartphone, x: 3.089, y: -3.269, color: black, size: small, shape: square, area: living_room, owner: hanako}
- {id: vase-1, class: Vase, x: 8.812, y: -2.005, color: white, size: medium, shape: triangle, area: kitchen, owner: shared}
- {id: smartphone-2, class: Smartphone, x: 4.206, y: 2.161, color: black, size: small, shape: square, area: living_room, owner: hanako}
- {id: glasses-1, class: Glasses, x: -1.051, y: 4.718, color: yellow, size: small, shape: round, area: living_room_north_bay, owner: jiro}
- {id: trash-bin-can-1, class: Trash bin Can, x: 5.226, y: 2.266, color: white, size: medium, shape: round, area: kitchen, owner: shared}
- {id: ball-1, class: Ball, x: 3.704, y: 4.996, color: yellow, size: medium, shape: round, area: living_room_north_bay, owner: jiro}
- {id: laptop-1, class: Laptop, x: -5.666, y: -0.114, color: blue, size: medium, shape: square, area: sleeping_area, owner: taro}
- {id: glasses-2, class: Glasses, x: 2.326, y: 1.935, color: black, size: small, shape: round, area: living_room, owner: hanako}
- {id: backpack-1, class: Backpack, x: 1.141, y: 4.683, color: red, size: large, shape: square, area: living_room_north_bay, owner: taro}
- {id: glasses-3, class: Glasses, x: -8.993, y: 0.813, color: blue, size: small, shape: round, area: sleeping_area, owner: taro}
