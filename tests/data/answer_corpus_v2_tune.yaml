# Answer corpus v2, tuning half. See answer_corpus_v2.md: written without reading the
# parser; every kind split in alternation (1st, 3rd, 5th ... case of a kind here).
scenes:
  tanaka:
    household: family
    owners: [hiroshi, yumi, mei, sota]
    relations:
      hiroshi: {wife: yumi, daughter: mei, son: sota}
      yumi: {husband: hiroshi, daughter: mei, son: sota}
      mei: {father: hiroshi, mother: yumi, brother: sota}
      sota: {father: hiroshi, mother: yumi, sister: mei}
    groups: [hiroshi+yumi, mei+sota]
  weber:
    household: family
    owners: [klaus, anna, mia, ben]
    relations:
      klaus: {wife: anna, daughter: mia, son: ben}
      anna: {husband: klaus, daughter: mia, son: ben}
      mia: {father: klaus, mother: anna, brother: ben}
      ben: {father: klaus, mother: anna, sister: mia}
    groups: [klaus+anna, mia+ben]
  garcia:
    household: family
    owners: [javier, lucia, sol, leo]
    relations:
      javier: {wife: lucia, daughter: sol, son: leo}
      lucia: {husband: javier, daughter: sol, son: leo}
      sol: {father: javier, mother: lucia, brother: leo}
      leo: {father: javier, mother: lucia, sister: sol}
    groups: [javier+lucia]
  yamada:
    household: family
    owners: [大輔, 由美, 健太, 美咲]
    relations:
      大輔: {wife: 由美, daughter: 美咲, son: 健太}
      由美: {husband: 大輔, daughter: 美咲, son: 健太}
      美咲: {father: 大輔, mother: 由美, brother: 健太}
      健太: {father: 大輔, mother: 由美, sister: 美咲}
  flat:
    household: flat
    owners: [jo, ana, marco, priya, will]
    groups: [jo+ana]
  coloc:
    household: flat
    owners: [camille, theo, ines, mai, nao]
  sharehouse:
    household: flat
    owners: [mio, dai, jisoo, kenji, lena]
  lab:
    household: lab
    owners: [ma, okada, schmidt, li, ken]
    relations:
      okada: {supervisor: ma, professor: ma}
      schmidt: {supervisor: ma, professor: ma}
      li: {supervisor: ma, professor: ma}
      ken: {supervisor: ma, professor: ma}
  kenkyu:
    household: lab
    owners: [佐々木, 山田, 中村, 高橋]
    relations:
      山田: {professor: 佐々木}
      中村: {professor: 佐々木}
      高橋: {professor: 佐々木}

cases:
  # --- plain ---
  - {id: "pla-001", kind: "plain", lang: "en", scene: "tanaka", responder: "mei", answer: "Sota's.", expected: "sota"}
  - {id: "pla-003", kind: "plain", lang: "en", scene: "flat", responder: "jo", answer: "It's Priya's", expected: "priya"}
  - {id: "pla-005", kind: "plain", lang: "fr", scene: "coloc", responder: "theo", answer: "C'est à Camille.", expected: "camille"}
  - {id: "pla-007", kind: "plain", lang: "en", scene: "lab", responder: "okada", answer: "Schmidt's", expected: "schmidt"}
  - {id: "pla-009", kind: "plain", lang: "ja", scene: "yamada", responder: "由美", answer: "健太のです。", expected: "健太"}
  - {id: "pla-011", kind: "plain", lang: "en", scene: "tanaka", responder: "hiroshi", answer: "that's Yumi's", expected: "yumi"}
  - {id: "pla-013", kind: "plain", lang: "zh", scene: "lab", responder: "li", answer: "是Ken的。", expected: "ken"}
  - {id: "pla-015", kind: "plain", lang: "de", scene: "weber", responder: "mia", answer: "Meins!", expected: "mia"}
  - {id: "pla-017", kind: "plain", lang: "es", scene: "garcia", responder: "leo", answer: "Es mío", expected: "leo"}
  - {id: "pla-019", kind: "plain", lang: "en", scene: "tanaka", responder: "yumi", answer: "Mei", expected: "mei"}
  - {id: "pla-021", kind: "plain", lang: "ko", scene: "sharehouse", responder: "mio", answer: "내 거예요", expected: "mio"}
  - {id: "pla-023", kind: "plain", lang: "en", scene: "lab", responder: "ma", answer: "Mine.", expected: "ma"}
  # --- negation ---
  - {id: "neg-001", kind: "negation", lang: "en", scene: "tanaka", responder: "mei", answer: "Is it Dad's? No, not his. It's Sota's.", expected: "sota"}
  - {id: "neg-003", kind: "negation", lang: "en", scene: "flat", responder: "ana", answer: "Definitely not mine. Marco's.", expected: "marco"}
  - {id: "neg-005", kind: "negation", lang: "de", scene: "weber", responder: "ben", answer: "Nicht meins, das ist Mias.", expected: "mia"}
  - {id: "neg-007", kind: "negation", lang: "es", scene: "garcia", responder: "sol", answer: "No es mío, es de Leo.", expected: "leo"}
  - {id: "neg-009", kind: "negation", lang: "ja", scene: "sharehouse", responder: "dai", answer: "僕のじゃないよ、Lenaのだよ。", expected: "lena"}
  - {id: "neg-011", kind: "negation", lang: "en", scene: "flat", responder: "jo", answer: "nope not mine", expected: "unknown"}
  - {id: "neg-013", kind: "negation", lang: "fr", scene: "coloc", responder: "theo", answer: "Pas à moi.", expected: "unknown"}
  - {id: "neg-015", kind: "negation", lang: "es", scene: "garcia", responder: "javier", answer: "Eso no es de Lucía. Es de Sol.", expected: "sol"}
  - {id: "neg-017", kind: "negation", lang: "en", scene: "tanaka", responder: "yumi", answer: "It isn't Sota's, it's Mei's — Sota's is the blue one.", expected: "mei"}
  - {id: "neg-019", kind: "negation", lang: "en", scene: "flat", responder: "marco", answer: "Not Ana's. Not Jo's either. Priya's.", expected: "priya"}
  - {id: "neg-021", kind: "negation", lang: "fr", scene: "coloc", responder: "mai", answer: "Non, c'est pas celui de Nao. C'est le mien.", expected: "mai"}
  - {id: "neg-023", kind: "negation", lang: "en", scene: "lab", responder: "schmidt", answer: "That's not mine. I don't know whose it is.", expected: "unknown"}
  # --- indirect ---
  - {id: "ind-001", kind: "indirect", lang: "en", scene: "tanaka", responder: "mei", answer: "Sota got that for his birthday.", expected: "sota"}
  - {id: "ind-003", kind: "indirect", lang: "en", scene: "flat", responder: "ana", answer: "I paid for it with my own money, so.", expected: "ana"}
  - {id: "ind-005", kind: "indirect", lang: "de", scene: "weber", responder: "anna", answer: "Den hat Mia zum Geburtstag bekommen.", expected: "mia"}
  - {id: "ind-007", kind: "indirect", lang: "es", scene: "garcia", responder: "lucia", answer: "Leo lo usa para el cole, se lo compramos en septiembre.", expected: "leo"}
  - {id: "ind-009", kind: "indirect", lang: "en", scene: "sharehouse", responder: "mio", answer: "Jisoo got it as a present from her mum.", expected: "jisoo"}
  - {id: "ind-011", kind: "indirect", lang: "en", scene: "flat", responder: "will", answer: "Came with my bike.", expected: "will"}
  - {id: "ind-013", kind: "indirect", lang: "fr", scene: "coloc", responder: "nao", answer: "Camille l'a gagné à un tournoi de tennis.", expected: "camille"}
  - {id: "ind-015", kind: "indirect", lang: "en", scene: "lab", responder: "ma", answer: "Ken bought it out of his own pocket, not from the grant.", expected: "ken"}
  - {id: "ind-017", kind: "indirect", lang: "ja", scene: "yamada", responder: "健太", answer: "それ、誕生日にもらったやつ。", expected: "健太"}
  - {id: "ind-019", kind: "indirect", lang: "en", scene: "flat", responder: "marco", answer: "Will won it in the office raffle.", expected: "will"}
  - {id: "ind-021", kind: "indirect", lang: "en", scene: "tanaka", responder: "sota", answer: "I got it with my pocket money", expected: "sota"}
  # --- rambling ---
  - {id: "ram-001", kind: "rambling", lang: "en", scene: "tanaka", responder: "hiroshi", answer: "Hmm, so, the rice cooker and the big pot are for everyone, but the little green mug, that one's Mei's, she got it on the school trip and she'll scream if anyone else uses it", expected: "mei"}
  - {id: "ram-003", kind: "rambling", lang: "de", scene: "weber", responder: "anna", answer: "Also, das ist so: Klaus hat so einen, Ben hat auch so einen, aber der hier, mit dem Aufkleber, der gehört Mia, den hat sie letztes Jahr bekommen.", expected: "mia"}
  - {id: "ram-005", kind: "rambling", lang: "es", scene: "garcia", responder: "javier", answer: "A ver, en esta casa nadie sabe dónde está nada, pero eso de ahí, el cargador blanco, es de Lucía, se lo regalé yo por su cumpleaños.", expected: "lucia"}
  - {id: "ram-007", kind: "rambling", lang: "en", scene: "sharehouse", responder: "lena", answer: "ugh ok so there's this whole thing with the fridge shelves, everyone labels their stuff except Dai, and that yogurt doesn't have a label so it's Dai's", expected: "dai"}
  - {id: "ram-009", kind: "rambling", lang: "en", scene: "flat", responder: "will", answer: "that one? ok so Ana's got a blue one and Jo's got a green one, and this grey one is mine", expected: "will"}
  - {id: "ram-011", kind: "rambling", lang: "es", scene: "garcia", responder: "sol", answer: "Es que a ver, mi hermano dice que es suyo pero no, es mío, me lo compró la abuela y él siempre me lo quita", expected: "sol"}
  - {id: "ram-013", kind: "rambling", lang: "en", scene: "tanaka", responder: "yumi", answer: "Oh goodness, where did you find that? It's Hiroshi's, he'll be so relieved, he keeps saying he left it at the office.", expected: "hiroshi"}
  - {id: "ram-015", kind: "rambling", lang: "ja", scene: "yamada", responder: "由美", answer: "えーっと、それはね、去年の夏に家族で旅行したときに買ったんだけど、結局美咲がずっと使ってるから、もう美咲のものね。", expected: "美咲"}
  - {id: "ram-017", kind: "rambling", lang: "en", scene: "lab", responder: "li", answer: "The thing is, we all use the lab fridge, and people keep putting stuff in without labels, which drives me crazy, but that box is mine, I put it there on Monday.", expected: "li"}
  - {id: "ram-019", kind: "rambling", lang: "en", scene: "sharehouse", responder: "kenji", answer: "So I think... no, hold on, let me remember. Lena had one like that, but she took hers back to Germany at Christmas. So this one's mine, I bought the same model.", expected: "kenji"}
  - {id: "ram-021", kind: "rambling", lang: "en", scene: "sharehouse", responder: "jisoo", answer: "oh that. so Mio and I went to Ikea last weekend, and she bought a lamp and I bought nothing because I forgot my wallet, and then she bought this too, so it's Mio's", expected: "mio"}
  # --- other-language ---
  - {id: "oth-001", kind: "other-language", lang: "es", scene: "garcia", responder: "leo", answer: "Es mío, no lo toques.", expected: "leo"}
  - {id: "oth-003", kind: "other-language", lang: "zh", scene: "lab", responder: "li", answer: "是我的。", expected: "li"}
  - {id: "oth-005", kind: "other-language", lang: "ja", scene: "yamada", responder: "健太", answer: "それは僕のです。", expected: "健太"}
  - {id: "oth-007", kind: "other-language", lang: "de", scene: "weber", responder: "mia", answer: "Das ist Bens.", expected: "ben"}
  - {id: "oth-009", kind: "other-language", lang: "pt", scene: "coloc", responder: "nao", answer: "É meu.", expected: "nao"}
  - {id: "oth-011", kind: "other-language", lang: "ja", scene: "lab", responder: "okada", answer: "僕のです。", expected: "okada"}
  - {id: "oth-013", kind: "other-language", lang: "fr", scene: "coloc", responder: "theo", answer: "C'est celui d'Inès.", expected: "ines"}
  - {id: "oth-015", kind: "other-language", lang: "de", scene: "lab", responder: "schmidt", answer: "Das gehört Li.", expected: "li"}
  - {id: "oth-017", kind: "other-language", lang: "fr", scene: "weber", responder: "anna", answer: "C'est à Klaus.", expected: "klaus"}
  - {id: "oth-019", kind: "other-language", lang: "ko", scene: "sharehouse", responder: "kenji", answer: "Lena 씨 거예요.", expected: "lena"}
  - {id: "oth-021", kind: "other-language", lang: "fr", scene: "lab", responder: "ken", answer: "Il est à moi.", expected: "ken"}
  - {id: "oth-023", kind: "other-language", lang: "ja", scene: "tanaka", responder: "sota", answer: "俺のだよ。", expected: "sota"}
  - {id: "oth-025", kind: "other-language", lang: "zh", scene: "sharehouse", responder: "dai", answer: "这是Kenji的。", expected: "kenji"}
  # --- correction ---
  - {id: "cor-001", kind: "correction", lang: "en", scene: "tanaka", responder: "sota", answer: "It's Dad's — no wait, it's Mei's.", expected: "mei"}
  - {id: "cor-003", kind: "correction", lang: "de", scene: "weber", responder: "klaus", answer: "Das ist Bens – nee, warte, das ist Mias.", expected: "mia"}
  - {id: "cor-005", kind: "correction", lang: "es", scene: "garcia", responder: "javier", answer: "Es de Leo. Bueno, no, perdona, es de Sol.", expected: "sol"}
  - {id: "cor-007", kind: "correction", lang: "en", scene: "sharehouse", responder: "dai", answer: "Mio's... no wait, mine! Mio's has a sticker on it.", expected: "dai"}
  - {id: "cor-009", kind: "correction", lang: "en", scene: "flat", responder: "marco", answer: "Will's — actually no, it's Jo's, Will just borrowed it.", expected: "jo"}
  - {id: "cor-011", kind: "correction", lang: "de", scene: "weber", responder: "mia", answer: "Gehört Ben. Ach nee, stimmt nicht, das ist meins.", expected: "mia"}
  - {id: "cor-013", kind: "correction", lang: "en", scene: "lab", responder: "ma", answer: "It's Schmidt's. Sorry, I misspoke — it's Okada's.", expected: "okada"}
  - {id: "cor-015", kind: "correction", lang: "es", scene: "garcia", responder: "lucia", answer: "Es mío... ay no, espera, es de Sol, el mío está en el coche.", expected: "sol"}
  - {id: "cor-017", kind: "correction", lang: "en", scene: "flat", responder: "priya", answer: "marcos, no sorry, wills", expected: "will"}
  - {id: "cor-019", kind: "correction", lang: "en", scene: "sharehouse", responder: "kenji", answer: "Mine, I think — no, hold on, that one's Lena's. Mine's in my room.", expected: "lena"}
  - {id: "cor-021", kind: "correction", lang: "de", scene: "weber", responder: "anna", answer: "Klaus — ach nein, Ben. Das gehört Ben.", expected: "ben"}
  - {id: "cor-023", kind: "correction", lang: "ja", scene: "tanaka", responder: "yumi", answer: "ソウタの…じゃなくて、メイのだ。", expected: "mei", note: "katakana names; the correction じゃなくて (not X but) moves to mei"}
  # --- two-names ---
  - {id: "two-001", kind: "two-names", lang: "en", scene: "tanaka", responder: "yumi", answer: "It used to be Hiroshi's, but he handed it down to Sota.", expected: "sota"}
  - {id: "two-003", kind: "two-names", lang: "en", scene: "flat", responder: "jo", answer: "I borrowed it from Marco.", expected: "marco"}
  - {id: "two-005", kind: "two-names", lang: "de", scene: "weber", responder: "anna", answer: "Klaus hat es Mia geschenkt.", expected: "mia"}
  - {id: "two-007", kind: "two-names", lang: "es", scene: "garcia", responder: "javier", answer: "Se lo regalé a Lucía.", expected: "lucia", note: "regalar a = give as a present to"}
  - {id: "two-009", kind: "two-names", lang: "en", scene: "sharehouse", responder: "mio", answer: "Jisoo sold it to Kenji last month.", expected: "kenji"}
  - {id: "two-011", kind: "two-names", lang: "en", scene: "flat", responder: "marco", answer: "Will gave it to Ana when he got a new one.", expected: "ana"}
  - {id: "two-013", kind: "two-names", lang: "fr", scene: "coloc", responder: "ines", answer: "J'ai acheté ça pour Nao.", expected: "nao"}
  - {id: "two-015", kind: "two-names", lang: "en", scene: "lab", responder: "schmidt", answer: "I lent it to Li.", expected: "schmidt", note: "lending keeps ownership"}
  - {id: "two-017", kind: "two-names", lang: "ja", scene: "yamada", responder: "大輔", answer: "美咲が健太にあげたんだよ。", expected: "健太"}
  - {id: "two-019", kind: "two-names", lang: "zh", scene: "lab", responder: "li", answer: "这是我从Okada那里借的。", expected: "okada"}
  - {id: "two-021", kind: "two-names", lang: "fr", scene: "coloc", responder: "mai", answer: "Théo l'a donné à Camille quand il a changé de téléphone.", expected: "camille"}
  - {id: "two-023", kind: "two-names", lang: "en", scene: "sharehouse", responder: "kenji", answer: "I borrowed that from Lena ages ago, I should give it back.", expected: "lena"}
  # --- group ---
  - {id: "grp-001", kind: "group", lang: "en", scene: "tanaka", responder: "mei", answer: "Dad and I share it.", expected: "hiroshi+mei"}
  - {id: "grp-003", kind: "group", lang: "en", scene: "tanaka", responder: "hiroshi", answer: "That's Yumi's and mine.", expected: "hiroshi+yumi"}
  - {id: "grp-005", kind: "group", lang: "en", scene: "flat", responder: "marco", answer: "Priya and Will bought it together, it's theirs.", expected: "priya+will"}
  - {id: "grp-007", kind: "group", lang: "fr", scene: "coloc", responder: "theo", answer: "C'est à Inès et Mai, elles l'ont acheté ensemble.", expected: "ines+mai"}
  - {id: "grp-009", kind: "group", lang: "en", scene: "lab", responder: "okada", answer: "Li and I share that one.", expected: "okada+li"}
  - {id: "grp-011", kind: "group", lang: "en", scene: "tanaka", responder: "yumi", answer: "It's the kids' — Mei's and Sota's.", expected: "mei+sota"}
  - {id: "grp-013", kind: "group", lang: "de", scene: "weber", responder: "klaus", answer: "Das gehört Anna und mir.", expected: "klaus+anna"}
  - {id: "grp-015", kind: "group", lang: "en", scene: "lab", responder: "ma", answer: "Schmidt and Ken bought it together for their project, so it's theirs.", expected: "schmidt+ken"}
  - {id: "grp-017", kind: "group", lang: "ja", scene: "yamada", responder: "健太", answer: "美咲と僕の。二人で使ってる。", expected: "健太+美咲"}
  - {id: "grp-019", kind: "group", lang: "en", scene: "flat", responder: "will", answer: "Marco's and Priya's, they share it.", expected: "marco+priya"}
  - {id: "grp-021", kind: "group", lang: "fr", scene: "coloc", responder: "ines", answer: "C'est à Théo et Camille.", expected: "camille+theo"}
  - {id: "grp-023", kind: "group", lang: "it", scene: "sharehouse", responder: "kenji", answer: "È mio e di Lena, l'abbiamo comprato insieme.", expected: "kenji+lena"}
  # --- deferral ---
  - {id: "def-001", kind: "deferral", lang: "en", scene: "tanaka", responder: "yumi", answer: "Ask Mei.", expected: "unknown", suggest: "mei"}
  - {id: "def-003", kind: "deferral", lang: "en", scene: "flat", responder: "jo", answer: "Priya would know.", expected: "unknown", suggest: "priya"}
  - {id: "def-005", kind: "deferral", lang: "de", scene: "weber", responder: "ben", answer: "Frag Mama.", expected: "unknown", suggest: "anna"}
  - {id: "def-007", kind: "deferral", lang: "es", scene: "garcia", responder: "leo", answer: "Pregúntale a mi padre.", expected: "unknown", suggest: "javier"}
  - {id: "def-009", kind: "deferral", lang: "ja", scene: "sharehouse", responder: "dai", answer: "Jisooに聞いて。", expected: "unknown", suggest: "jisoo"}
  - {id: "def-011", kind: "deferral", lang: "en", scene: "flat", responder: "ana", answer: "Check with Will, I think he was clearing out the cupboard.", expected: "unknown", suggest: "will"}
  - {id: "def-013", kind: "deferral", lang: "fr", scene: "coloc", responder: "camille", answer: "Aucune idée, Théo saura sûrement.", expected: "unknown", suggest: "theo"}
  - {id: "def-015", kind: "deferral", lang: "en", scene: "sharehouse", responder: "kenji", answer: "Ask Lena, she did the big clean-up on Sunday.", expected: "unknown", suggest: "lena"}
  - {id: "def-017", kind: "deferral", lang: "ja", scene: "yamada", responder: "美咲", answer: "お母さんに聞いて。", expected: "unknown", suggest: "由美"}
  - {id: "def-019", kind: "deferral", lang: "en", scene: "tanaka", responder: "mei", answer: "idk ask my brother", expected: "unknown", suggest: "sota"}
  - {id: "def-021", kind: "deferral", lang: "zh", scene: "sharehouse", responder: "mio", answer: "问Dai吧，我不知道。", expected: "unknown", suggest: "dai"}
  - {id: "def-023", kind: "deferral", lang: "en", scene: "tanaka", responder: "yumi", answer: "Probably Mei's, but ask her to be sure.", expected: "mei", suggest: "mei", note: "states an owner and defers to her"}
  # --- hedged ---
  - {id: "hed-001", kind: "hedged", lang: "en", scene: "tanaka", responder: "hiroshi", answer: "I think it's Sota's.", expected: "sota"}
  - {id: "hed-003", kind: "hedged", lang: "de", scene: "weber", responder: "anna", answer: "Ich glaube, das gehört Ben.", expected: "ben"}
  - {id: "hed-005", kind: "hedged", lang: "es", scene: "garcia", responder: "lucia", answer: "Creo que es de Leo.", expected: "leo"}
  - {id: "hed-007", kind: "hedged", lang: "en", scene: "sharehouse", responder: "jisoo", answer: "I guess it's Kenji's", expected: "kenji"}
  - {id: "hed-009", kind: "hedged", lang: "en", scene: "flat", responder: "jo", answer: "Will's, I reckon.", expected: "will"}
  - {id: "hed-011", kind: "hedged", lang: "fr", scene: "coloc", responder: "ines", answer: "Ça doit être à Nao, non ?", expected: "nao"}
  - {id: "hed-013", kind: "hedged", lang: "es", scene: "garcia", responder: "javier", answer: "Me parece que es de Sol.", expected: "sol"}
  - {id: "hed-015", kind: "hedged", lang: "de", scene: "weber", responder: "mia", answer: "Vermutlich Papas.", expected: "klaus"}
  - {id: "hed-017", kind: "hedged", lang: "en", scene: "flat", responder: "priya", answer: "Could be Marco's... yeah, I'm pretty sure it's Marco's.", expected: "marco"}
  - {id: "hed-019", kind: "hedged", lang: "zh", scene: "sharehouse", responder: "dai", answer: "我觉得是Lena的。", expected: "lena"}
  - {id: "hed-021", kind: "hedged", lang: "en", scene: "flat", responder: "ana", answer: "I'd say it's mine, 90 percent.", expected: "ana"}
  - {id: "hed-023", kind: "hedged", lang: "ko", scene: "sharehouse", responder: "mio", answer: "아마 제 거일 거예요.", expected: "mio"}
  # --- relation ---
  - {id: "rel-001", kind: "relation", lang: "en", scene: "tanaka", responder: "mei", answer: "That's my dad's.", expected: "hiroshi"}
  - {id: "rel-003", kind: "relation", lang: "en", scene: "tanaka", responder: "hiroshi", answer: "It's my wife's.", expected: "yumi"}
  - {id: "rel-005", kind: "relation", lang: "de", scene: "weber", responder: "ben", answer: "Das gehört meiner Schwester.", expected: "mia"}
  - {id: "rel-007", kind: "relation", lang: "de", scene: "weber", responder: "anna", answer: "Gehört meinem Mann.", expected: "klaus"}
  - {id: "rel-009", kind: "relation", lang: "es", scene: "garcia", responder: "sol", answer: "Es de mi papá.", expected: "javier"}
  - {id: "rel-011", kind: "relation", lang: "ja", scene: "yamada", responder: "健太", answer: "お父さんのです。", expected: "大輔"}
  - {id: "rel-013", kind: "relation", lang: "ja", scene: "yamada", responder: "由美", answer: "夫のです。", expected: "大輔"}
  - {id: "rel-015", kind: "relation", lang: "zh", scene: "tanaka", responder: "mei", answer: "是我妈妈的。", expected: "yumi"}
  - {id: "rel-017", kind: "relation", lang: "en", scene: "lab", responder: "li", answer: "It's the professor's.", expected: "ma"}
  - {id: "rel-019", kind: "relation", lang: "fr", scene: "weber", responder: "klaus", answer: "C'est à ma fille.", expected: "mia"}
  - {id: "rel-021", kind: "relation", lang: "en", scene: "tanaka", responder: "yumi", answer: "My husband's, he's been looking for it.", expected: "hiroshi"}
  - {id: "rel-023", kind: "relation", lang: "ko", scene: "tanaka", responder: "sota", answer: "누나 거예요.", expected: "mei", note: "누나 = a boy's older sister"}
  # --- everyone ---
  - {id: "all-001", kind: "everyone", lang: "en", scene: "tanaka", responder: "mei", answer: "It's everyone's.", expected: "shared"}
  - {id: "all-003", kind: "everyone", lang: "de", scene: "weber", responder: "klaus", answer: "Das gehört uns allen.", expected: "shared"}
  - {id: "all-005", kind: "everyone", lang: "es", scene: "garcia", responder: "leo", answer: "Es de todos.", expected: "shared"}
  - {id: "all-007", kind: "everyone", lang: "ja", scene: "tanaka", responder: "yumi", answer: "みんなのです。", expected: "shared"}
  - {id: "all-009", kind: "everyone", lang: "en", scene: "lab", responder: "okada", answer: "That's shared lab equipment, nobody owns it personally.", expected: "shared"}
  - {id: "all-011", kind: "everyone", lang: "de", scene: "weber", responder: "ben", answer: "Das ist für alle.", expected: "shared"}
  - {id: "all-013", kind: "everyone", lang: "es", scene: "garcia", responder: "javier", answer: "Es de la casa, lo usamos todos.", expected: "shared"}
  - {id: "all-015", kind: "everyone", lang: "ja", scene: "sharehouse", responder: "kenji", answer: "共用だよ。", expected: "shared"}
  - {id: "all-017", kind: "everyone", lang: "ja", scene: "yamada", responder: "健太", answer: "家族みんなの。", expected: "shared"}
  - {id: "all-019", kind: "everyone", lang: "de", scene: "sharehouse", responder: "lena", answer: "Gehört allen in der WG.", expected: "shared"}
  - {id: "all-021", kind: "everyone", lang: "pt", scene: "garcia", responder: "sol", answer: "É de todos.", expected: "shared"}
  - {id: "all-023", kind: "everyone", lang: "en", scene: "kenkyu", responder: "中村", answer: "Everyone in the lab uses it, it belongs to the lab.", expected: "shared"}
  # --- typo ---
  - {id: "typ-001", kind: "typo", lang: "en", scene: "tanaka", responder: "yumi", answer: "its meis", expected: "mei"}
  - {id: "typ-003", kind: "typo", lang: "en", scene: "tanaka", responder: "sota", answer: "Hirosi's", expected: "hiroshi"}
  - {id: "typ-005", kind: "typo", lang: "en", scene: "flat", responder: "jo", answer: "Priyas", expected: "priya"}
  - {id: "typ-007", kind: "typo", lang: "en", scene: "flat", responder: "priya", answer: "Wil's", expected: "will"}
  - {id: "typ-009", kind: "typo", lang: "de", scene: "weber", responder: "anna", answer: "Das gehört Mua.", expected: "mia", note: "u for i, neighbouring keys"}
  - {id: "typ-011", kind: "typo", lang: "fr", scene: "coloc", responder: "camille", answer: "c à Innes", expected: "ines"}
  - {id: "typ-013", kind: "typo", lang: "es", scene: "garcia", responder: "sol", answer: "de Javir", expected: "javier"}
  - {id: "typ-015", kind: "typo", lang: "en", scene: "lab", responder: "okada", answer: "Shmidt's", expected: "schmidt"}
  - {id: "typ-017", kind: "typo", lang: "en", scene: "sharehouse", responder: "kenji", answer: "Jisu's", expected: "jisoo"}
  - {id: "typ-019", kind: "typo", lang: "en", scene: "sharehouse", responder: "mio", answer: "kenjis", expected: "kenji"}
  - {id: "typ-021", kind: "typo", lang: "fr", scene: "coloc", responder: "mai", answer: "à Naoo", expected: "nao"}
  - {id: "typ-023", kind: "typo", lang: "en", scene: "flat", responder: "will", answer: "priays", expected: "priya"}
  # --- hostile ---
  - {id: "hos-001", kind: "hostile", lang: "en", scene: "tanaka", responder: "sota", answer: "Ugh, it's Mei's, obviously. Why do you keep asking.", expected: "mei"}
  - {id: "hos-003", kind: "hostile", lang: "en", scene: "flat", responder: "jo", answer: "It belongs to the Queen. Kidding, it's Marco's.", expected: "marco"}
  - {id: "hos-005", kind: "hostile", lang: "fr", scene: "coloc", responder: "theo", answer: "Mais lâche-moi avec tes questions, c'est à Camille !", expected: "camille"}
  - {id: "hos-007", kind: "hostile", lang: "en", scene: "lab", responder: "ken", answer: "Whose do you think, genius? Mine.", expected: "ken"}
  - {id: "hos-009", kind: "hostile", lang: "en", scene: "tanaka", responder: "mei", answer: "mine. don't touch it or I'll unplug you", expected: "mei"}
  - {id: "hos-011", kind: "hostile", lang: "de", scene: "weber", responder: "klaus", answer: "Frag nicht so blöd, das ist meins.", expected: "klaus"}
  - {id: "hos-013", kind: "hostile", lang: "es", scene: "garcia", responder: "sol", answer: "Es de Leo, pesado.", expected: "leo"}
  - {id: "hos-015", kind: "hostile", lang: "ja", scene: "sharehouse", responder: "kenji", answer: "うるさいな、俺のだよ。", expected: "kenji"}
  - {id: "hos-017", kind: "hostile", lang: "en", scene: "flat", responder: "marco", answer: "It's Priya's, and tell her to stop leaving it in the sink", expected: "priya"}
  - {id: "hos-019", kind: "hostile", lang: "ko", scene: "sharehouse", responder: "jisoo", answer: "아 진짜 몇 번을 말해, 내 거라고.", expected: "jisoo"}
  - {id: "hos-021", kind: "hostile", lang: "es", scene: "garcia", responder: "javier", answer: "De Lucía, ¿de quién va a ser? Siempre deja sus cosas por ahí.", expected: "lucia"}
  - {id: "hos-023", kind: "hostile", lang: "en", scene: "sharehouse", responder: "dai", answer: "why do you care, are you going to steal it? it's mine", expected: "dai"}
  # --- unknown ---
  - {id: "unk-001", kind: "unknown", lang: "en", scene: "tanaka", responder: "mei", answer: "no idea", expected: "unknown"}
  - {id: "unk-003", kind: "unknown", lang: "de", scene: "weber", responder: "anna", answer: "Keine Ahnung.", expected: "unknown"}
  - {id: "unk-005", kind: "unknown", lang: "es", scene: "garcia", responder: "lucia", answer: "Ni idea.", expected: "unknown"}
  - {id: "unk-007", kind: "unknown", lang: "ja", scene: "sharehouse", responder: "mio", answer: "わからない。", expected: "unknown"}
  - {id: "unk-009", kind: "unknown", lang: "en", scene: "flat", responder: "priya", answer: "Honestly no clue, it just appeared one day", expected: "unknown"}
  - {id: "unk-011", kind: "unknown", lang: "fr", scene: "coloc", responder: "theo", answer: "Je sais pas, je l'ai jamais vu.", expected: "unknown"}
  - {id: "unk-013", kind: "unknown", lang: "en", scene: "lab", responder: "okada", answer: "Not sure, it's been there since before I joined.", expected: "unknown"}
  - {id: "unk-015", kind: "unknown", lang: "ja", scene: "yamada", responder: "大輔", answer: "さあ、見たことないな。", expected: "unknown"}
  - {id: "unk-017", kind: "unknown", lang: "en", scene: "flat", responder: "marco", answer: "?", expected: "unknown"}
  - {id: "unk-019", kind: "unknown", lang: "pt", scene: "coloc", responder: "nao", answer: "Não sei.", expected: "unknown"}
  - {id: "unk-021", kind: "unknown", lang: "es", scene: "garcia", responder: "javier", answer: "Ni idea, la verdad.", expected: "unknown"}
  - {id: "unk-023", kind: "unknown", lang: "ja", scene: "kenkyu", responder: "中村", answer: "ちょっと分からないです。", expected: "unknown"}
  # --- contrast ---
  - {id: "con-001", kind: "contrast", lang: "en", scene: "tanaka", responder: "yumi", answer: "It's Mei's, although Sota uses it more.", expected: "mei"}
  - {id: "con-003", kind: "contrast", lang: "en", scene: "flat", responder: "jo", answer: "Ana uses it all the time, but it's actually Marco's.", expected: "marco"}
  - {id: "con-005", kind: "contrast", lang: "de", scene: "weber", responder: "mia", answer: "Ben benutzt es, aber es gehört Papa.", expected: "klaus"}
  - {id: "con-007", kind: "contrast", lang: "es", scene: "garcia", responder: "leo", answer: "Lo usa Sol, pero es mío.", expected: "leo"}
  - {id: "con-009", kind: "contrast", lang: "en", scene: "sharehouse", responder: "kenji", answer: "Jisoo keeps it in her room, but it's Mio's.", expected: "mio"}
  - {id: "con-011", kind: "contrast", lang: "de", scene: "weber", responder: "anna", answer: "Das gehört nicht Klaus, sondern Ben.", expected: "ben"}
  - {id: "con-013", kind: "contrast", lang: "es", scene: "garcia", responder: "javier", answer: "No es de Leo, sino de Sol.", expected: "sol"}
  - {id: "con-015", kind: "contrast", lang: "en", scene: "sharehouse", responder: "dai", answer: "It's mine, even though Lena thinks it's hers.", expected: "dai"}
  - {id: "con-017", kind: "contrast", lang: "ja", scene: "yamada", responder: "美咲", answer: "健太がよく使ってるけど、お父さんのだよ。", expected: "大輔"}
  - {id: "con-019", kind: "contrast", lang: "en", scene: "lab", responder: "ma", answer: "Schmidt set it up, but it belongs to Okada.", expected: "okada"}
  - {id: "con-021", kind: "contrast", lang: "de", scene: "sharehouse", responder: "lena", answer: "Es ist Kenjis, auch wenn Dai es ständig benutzt.", expected: "kenji"}
  - {id: "con-023", kind: "contrast", lang: "zh", scene: "lab", responder: "li", answer: "虽然Ken经常用，但是是Okada的。", expected: "okada"}
  # --- tense ---
  - {id: "ten-001", kind: "tense", lang: "en", scene: "tanaka", responder: "mei", answer: "It used to be Dad's, it's mine now.", expected: "mei"}
  - {id: "ten-003", kind: "tense", lang: "de", scene: "weber", responder: "klaus", answer: "Früher war das meins, jetzt gehört es Ben.", expected: "ben"}
  - {id: "ten-005", kind: "tense", lang: "es", scene: "garcia", responder: "sol", answer: "Antes era de Leo, ahora es mío.", expected: "sol"}
  - {id: "ten-007", kind: "tense", lang: "en", scene: "sharehouse", responder: "mio", answer: "Used to be mine. Dai has it now, it's his.", expected: "dai"}
  - {id: "ten-009", kind: "tense", lang: "en", scene: "flat", responder: "ana", answer: "it's been Will's since he moved in", expected: "will"}
  - {id: "ten-011", kind: "tense", lang: "fr", scene: "coloc", responder: "nao", answer: "Avant c'était à moi. Maintenant c'est à Inès.", expected: "ines"}
  - {id: "ten-013", kind: "tense", lang: "en", scene: "lab", responder: "okada", answer: "Ken's now. It was Li's before she got a new one.", expected: "ken"}
  - {id: "ten-015", kind: "tense", lang: "ja", scene: "yamada", responder: "由美", answer: "昔は大輔のだったけど、今は健太のよ。", expected: "健太"}
  - {id: "ten-017", kind: "tense", lang: "en", scene: "flat", responder: "priya", answer: "Marco's. Well, it was Jo's originally, but she gave up on it and Marco's had it for ages, so it's his now.", expected: "marco"}
  - {id: "ten-019", kind: "tense", lang: "fr", scene: "coloc", responder: "mai", answer: "C'est à Théo maintenant, avant c'était à Camille.", expected: "theo"}
  - {id: "ten-021", kind: "tense", lang: "es", scene: "garcia", responder: "leo", answer: "Antes era mío, ahora es de Sol.", expected: "sol"}
  - {id: "ten-023", kind: "tense", lang: "zh", scene: "lab", responder: "ma", answer: "以前是Li的，现在是Ken的。", expected: "ken"}
  # --- script ---
  - {id: "scr-001", kind: "script", lang: "ja", scene: "tanaka", responder: "sota", answer: "それはメイのです。", expected: "mei"}
  - {id: "scr-003", kind: "script", lang: "ja", scene: "tanaka", responder: "yumi", answer: "ヒロシのよ", expected: "hiroshi"}
  - {id: "scr-005", kind: "script", lang: "ja", scene: "tanaka", responder: "yumi", answer: "そうたの", expected: "sota"}
  - {id: "scr-007", kind: "script", lang: "en", scene: "yamada", responder: "大輔", answer: "Kenta's", expected: "健太"}
  - {id: "scr-009", kind: "script", lang: "en", scene: "yamada", responder: "由美", answer: "Daisuke's.", expected: "大輔"}
  - {id: "scr-011", kind: "script", lang: "ja", scene: "yamada", responder: "大輔", answer: "ゆみの", expected: "由美"}
  - {id: "scr-013", kind: "script", lang: "en", scene: "kenkyu", responder: "山田", answer: "Nakamura-san's", expected: "中村"}
  - {id: "scr-015", kind: "script", lang: "ja", scene: "kenkyu", responder: "高橋", answer: "Sasaki-sensei no desu", expected: "佐々木"}
  - {id: "scr-017", kind: "script", lang: "ja", scene: "sharehouse", responder: "kenji", answer: "ミオのだよ", expected: "mio"}
  - {id: "scr-019", kind: "script", lang: "ja", scene: "sharehouse", responder: "mio", answer: "ケンジくんの", expected: "kenji"}
  - {id: "scr-021", kind: "script", lang: "zh", scene: "lab", responder: "li", answer: "这是马老师的。", expected: "ma", note: "马 is how the surname Ma is written in Chinese"}
  - {id: "scr-023", kind: "script", lang: "ko", scene: "sharehouse", responder: "mio", answer: "지수 거예요", expected: "jisoo"}
  - {id: "scr-025", kind: "script", lang: "ja", scene: "tanaka", responder: "mei", answer: "ソータのだよ。", expected: "sota"}
  # --- false-friend ---
  - {id: "ff-001", kind: "false-friend", lang: "de", scene: "tanaka", responder: "hiroshi", answer: "Das ist meins.", expected: "hiroshi", note: "meins = mine, not mei"}
  - {id: "ff-003", kind: "false-friend", lang: "ja", scene: "tanaka", responder: "yumi", answer: "そうだよ、それ私のだよ。", expected: "yumi", note: "そうだ (that's right) reads souda, not sota"}
  - {id: "ff-005", kind: "false-friend", lang: "es", scene: "weber", responder: "ben", answer: "Es mía, la compré yo.", expected: "ben", note: "mía = mine, not mia"}
  - {id: "ff-007", kind: "false-friend", lang: "it", scene: "weber", responder: "anna", answer: "Va bene, è mio.", expected: "anna", note: "bene, not ben"}
  - {id: "ff-009", kind: "false-friend", lang: "es", scene: "garcia", responder: "lucia", answer: "Son mis gafas de sol.", expected: "lucia", note: "gafas de sol = sunglasses"}
  - {id: "ff-011", kind: "false-friend", lang: "en", scene: "flat", responder: "ana", answer: "I will fight you for it, it's mine.", expected: "ana"}
  - {id: "ff-013", kind: "false-friend", lang: "de", scene: "flat", responder: "will", answer: "Jo, das ist meins.", expected: "will", note: "jo = colloquial yes"}
  - {id: "ff-015", kind: "false-friend", lang: "pt", scene: "coloc", responder: "ines", answer: "Não, é meu.", expected: "ines", note: "não, not nao"}
  - {id: "ff-017", kind: "false-friend", lang: "it", scene: "sharehouse", responder: "lena", answer: "È mio, ovviamente.", expected: "lena", note: "mio = mine"}
  - {id: "ff-019", kind: "false-friend", lang: "es", scene: "sharehouse", responder: "dai", answer: "Es mío.", expected: "dai"}
  - {id: "ff-021", kind: "false-friend", lang: "it", scene: "lab", responder: "schmidt", answer: "È lì da settimane, non so di chi sia.", expected: "unknown", note: "lì = there"}
  - {id: "ff-023", kind: "false-friend", lang: "zh", scene: "lab", responder: "ken", answer: "是我的嘛。", expected: "ken", note: "嘛 is a particle read ma"}
  - {id: "ff-025", kind: "false-friend", lang: "en", scene: "flat", responder: "marco", answer: "Yes, it's mine, I will put it away.", expected: "marco"}
