# The commonsense table of the rules backend's profile prior (docs/profiles.md).
#
# Provenance: written for the actowl project by its authors from everyday knowledge of who
# owns what in a home or a laboratory; it is not taken from any data set or model. Each tag
# (a role, an age group, an interest) lists object classes with a likelihood ratio: how many
# times likelier an owner with that tag owns an object of the class than an owner without
# it. Classes a tag does not list have ratio 1 (the tag says nothing about them). Ratios are
# round numbers on one scale: 8 "almost only such a person owns one", 4 "typically theirs",
# 2 "somewhat more often theirs", 0.5 "rarely theirs". Synonyms are the words a free-text
# profile or a statement ("Taro is a doctor", "太郎は医者です") may use for the tag; an
# interest's synonyms are those of a Japanese statement ("花子は料理が好きです").
version: 1
roles:
  student:
    synonyms: [pupil, schoolboy, schoolgirl, undergraduate, university student, 学生, 大学生, 生徒]
    classes: {Textbook: 8, Notebook: 4, Pencil Case: 6, Backpack: 3, Calculator: 4, Book: 2, Laptop: 1.5}
  nurse:
    synonyms: [night nurse, carer, caregiver, 看護師, 看護婦]
    classes: {Stethoscope: 8, Scrubs: 8, Face Mask: 4, Thermometer: 4, Nurse Shoes: 6, Watch: 1.5}
  doctor:
    synonyms: [physician, surgeon, gp, 医者, 医師]
    classes: {Stethoscope: 6, White Coat: 8, Medical Bag: 6, Face Mask: 3, Pager: 6}
  chef:
    synonyms: [cook, baker, 料理人, シェフ, コック]
    classes: {Apron: 8, Chef Knife: 8, Cookbook: 6, Chef Hat: 8, Whisk: 4}
  musician:
    synonyms: [guitarist, pianist, singer, violinist, 音楽家, ミュージシャン]
    classes: {Guitar: 8, Headphones: 3, Sheet Music: 8, Metronome: 8, Violin: 8}
  athlete:
    synonyms: [runner, footballer, player, swimmer, スポーツ選手, 選手, アスリート]
    classes: {Running Shoes: 8, Dumbbell: 6, Yoga Mat: 4, Sports Bag: 6, Ball: 3, Bottle: 2}
  office worker:
    synonyms: [salaryman, manager, accountant, clerk, engineer, programmer, 会社員, サラリーマン, 事務員]
    classes: {Briefcase: 8, Necktie: 8, Laptop: 3, Smartphone: 1.5, Business Card Holder: 8}
  gardener:
    synonyms: [farmer, florist, 庭師, 農家]
    classes: {Gardening Gloves: 8, Watering Can: 6, Pruning Shears: 8, Sun Hat: 4}
  artist:
    synonyms: [painter, illustrator, designer, 画家, 芸術家, デザイナー]
    classes: {Paintbrush: 8, Sketchbook: 8, Easel: 8, Palette: 8}
  researcher:
    synonyms: [scientist, professor, postdoc, phd student, 研究者, 科学者, 教授]
    classes: {Lab Coat: 8, Safety Goggles: 6, Lab Notebook: 8, Pipette: 6, Laptop: 2, Book: 2}
age_groups:
  child:
    classes: {Toy Car: 8, Teddy Bear: 8, Crayons: 8, Picture Book: 8, Ball: 3, Backpack: 1.5, Briefcase: 0.2, Necktie: 0.2, Cane: 0.1}
  teen:
    classes: {Game Console: 6, Headphones: 3, Smartphone: 2, Skateboard: 8, Textbook: 2}
  adult:
    classes: {Toy Car: 0.3, Teddy Bear: 0.3, Crayons: 0.3}
  senior:
    classes: {Reading Glasses: 8, Cane: 8, Pill Box: 8, Hearing Aid: 8, Glasses: 2, Toy Car: 0.2, Skateboard: 0.2}
interests:
  cooking: {synonyms: [料理], classes: {Apron: 3, Cookbook: 4, Chef Knife: 2, Whisk: 3}}
  music: {synonyms: [音楽], classes: {Guitar: 4, Headphones: 3, Sheet Music: 4, Metronome: 4}}
  sports: {synonyms: [スポーツ, 運動], classes: {Running Shoes: 4, Ball: 3, Dumbbell: 3, Yoga Mat: 3, Sports Bag: 3}}
  reading: {synonyms: [読書], classes: {Book: 3, Picture Book: 2, Reading Glasses: 2, Cookbook: 1.5}}
  gaming: {synonyms: [ゲーム], classes: {Game Console: 6, Headphones: 2}}
  art: {synonyms: [絵, 美術, アート], classes: {Paintbrush: 4, Sketchbook: 4, Crayons: 2, Palette: 4}}
  gardening: {synonyms: [園芸, ガーデニング], classes: {Gardening Gloves: 4, Watering Can: 4, Pruning Shears: 4, Sun Hat: 2}}
