# Held-out object classes for the sentence-embedding extra (benchmarks/embedding_classes.py):
# names a scene might use that the commonsense table does not list, each labelled owned (1)
# or shared (0) for one environment by everyday judgement. Written before the embedding code
# ran; nothing in the method (k, weights) was chosen by looking at results on this list.
# Names that the table does match (synonym, plural, fuzzy) are reported and left out.
household:
  owned: [Earbuds, Hairbrush, Lipstick, Diary, Sunglasses, Necklace, Slippers, Pajamas,
          Perfume, Sweater, Belt, Bracelet, Sneakers, Baseball Cap, Hoodie, Nail Polish,
          Retainer, Inhaler, Pacifier, E-reader, Smartwatch, Hearing Aid, Shaver, Passport,
          Handkerchief, Violin, Sketchbook, Harmonica, Thermos, Hair Clip, Earrings, Gym Bag,
          Raincoat, Pocket Knife, Student ID]
  shared: [Bookcase, Ceiling Light, Doormat, Coat Rack, Fruit Bowl, Salt Shaker, Blender,
           Dish Rack, Ironing Board, Laundry Basket, Broom, Mop, First Aid Kit, Smoke Detector,
           Thermostat, Bread Box, Spice Rack, Dustpan, Umbrella Stand, Shoe Rack, Garden Hose,
           Toolbox, Extension Cord, Air Purifier, Humidifier, Piano, Board Game, Bath Mat,
           Dish Soap, Ladle, Frying Pan, Colander, Whisk, Stepladder, Recycling Bin]
laboratory:
  owned: [Safety Goggles, Name Badge, Thesis Draft, Lanyard, Lab Notebook, Earbuds,
          Sunglasses, Hoodie, Thermos, Lunch Bag, Planner, Reading Glasses]
  shared: [Centrifuge, Fume Hood, 3D Printer, Autoclave, Incubator, Spectrometer,
           Coffee Machine, Water Cooler, Paper Shredder, Label Maker, Server Rack,
           Conference Phone, Power Supply, Function Generator, Glovebox, Vortex Mixer,
           Hot Plate, Analytical Balance, Freezer, Bookcase, First Aid Kit, Recycling Bin]
