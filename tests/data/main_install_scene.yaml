# A scene with what the bundled ones lack, for the main-install probe (tests/main_install_probe.py):
# classes the commonsense table does not know, a group, no areas, a non-ASCII owner.
name: main-install-probe
environment: household
owners: [kenji, zoë, 美咲]
groups:
  - [kenji, zoë]
relations:
  zoë: {father: kenji}
objects:
  - {id: mat-1, class: Yoga Mat, x: 1.0, y: 1.0, color: blue, size: large, shape: square, owner: zoë}
  - {id: fuge-1, class: Centrifuge, x: 1.3, y: 0.8, color: white, size: medium, shape: round, owner: kenji}
  - {id: cup-1, class: Cup, x: 1.1, y: 1.2, color: blue, size: small, shape: round, owner: zoë}
  - {id: cup-2, class: Cup, x: 5.0, y: 5.0, color: red, size: small, shape: round, owner: 美咲}
  - {id: book-1, class: Book, x: 5.2, y: 4.8, color: red, size: medium, shape: square, owner: 美咲}
  - {id: kite-1, class: Kite, x: 5.1, y: 5.3, color: red, size: large, shape: square, owner: 美咲}
  - {id: laptop-1, class: Laptop, x: 9.0, y: 1.0, color: black, size: medium, shape: square, owner: kenji}
  - {id: glasses-1, class: Glasses, x: 9.2, y: 1.1, color: black, size: small, shape: square, owner: kenji}
  - {id: sofa-1, class: Sofa, x: 3.0, y: 8.0, color: yellow, size: large, shape: square, owner: [kenji, zoë]}
  - {id: clock-1, class: Clock, x: 7.0, y: 8.0, color: white, size: medium, shape: round, owner: shared}
