# Answer corpus v2, test half. See answer_corpus_v2.md: written without reading the
# parser; every kind split in alternation (2nd, 4th, 6th ... case of a kind here).
# Report on this half once; never tune on it.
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
  - {id: "pla-002", kind: "plain", lang: "en", scene: "tanaka", responder: "sota", answer: "mine", expected: "sota"}
  - {id: "pla-004", kind: "plain", lang: "de", scene: "weber", responder: "anna", answer: "Das gehört Ben.", expected: "ben"}
  - {id: "pla-006", kind: "plain", lang: "es", scene: "garcia", responder: "lucia", answer: "Es de Javier.", expected: "javier"}
  - {id: "pla-008", kind: "plain", lang: "en", scene: "sharehouse", responder: "lena", answer: "Dai", expected: "dai"}
  - {id: "pla-010", kind: "plain", lang: "ja", scene: "kenkyu", responder: "山田", answer: "中村さんのです", expected: "中村"}
  - {id: "pla-012", kind: "plain", lang: "en", scene: "flat", responder: "marco", answer: "ana's", expected: "ana"}
  - {id: "pla-014", kind: "plain", lang: "en", scene: "sharehouse", responder: "jisoo", answer: "Kenji's!", expected: "kenji"}
  - {id: "pla-016", kind: "plain", lang: "fr", scene: "coloc", responder: "ines", answer: "à moi", expected: "ines"}
  - {id: "pla-018", kind: "plain", lang: "en", scene: "flat", responder: "will", answer: "Jo's", expected: "jo"}
  - {id: "pla-020", kind: "plain", lang: "de", scene: "lab", responder: "schmidt", answer: "Gehört Okada.", expected: "okada"}
  - {id: "pla-022", kind: "plain", lang: "pt", scene: "coloc", responder: "nao", answer: "É do Théo.", expected: "theo"}
  - {id: "pla-024", kind: "plain", lang: "ja", scene: "kenkyu", responder: "佐々木", answer: "高橋君のだね。", expected: "高橋"}
  # --- negation ---
  - {id: "neg-002", kind: "negation", lang: "en", scene: "tanaka", responder: "sota", answer: "not mine, it's Mei's", expected: "mei"}
  - {id: "neg-004", kind: "negation", lang: "en", scene: "flat", responder: "priya", answer: "It's not Will's, it's Jo's", expected: "jo"}
  - {id: "neg-006", kind: "negation", lang: "fr", scene: "coloc", responder: "camille", answer: "Non, c'est pas à moi, c'est à Inès.", expected: "ines"}
  - {id: "neg-008", kind: "negation", lang: "en", scene: "lab", responder: "ken", answer: "Not Okada's — Li's.", expected: "li"}
  - {id: "neg-010", kind: "negation", lang: "en", scene: "tanaka", responder: "hiroshi", answer: "No no, that isn't Yumi's, she doesn't even drink coffee. It's mine.", expected: "hiroshi"}
  - {id: "neg-012", kind: "negation", lang: "de", scene: "weber", responder: "klaus", answer: "Das ist nicht Annas. Gehört Ben.", expected: "ben"}
  - {id: "neg-014", kind: "negation", lang: "en", scene: "lab", responder: "okada", answer: "It's not the professor's, it's Schmidt's.", expected: "schmidt"}
  - {id: "neg-016", kind: "negation", lang: "en", scene: "sharehouse", responder: "kenji", answer: "Not Mio's and not mine. It's Jisoo's.", expected: "jisoo"}
  - {id: "neg-018", kind: "negation", lang: "ja", scene: "yamada", responder: "美咲", answer: "お兄ちゃんのじゃないよ、私の。", expected: "美咲"}
  - {id: "neg-020", kind: "negation", lang: "zh", scene: "lab", responder: "li", answer: "不是我的，是Schmidt的。", expected: "schmidt"}
  - {id: "neg-022", kind: "negation", lang: "de", scene: "weber", responder: "mia", answer: "Nee, das gehört nicht Ben.", expected: "unknown"}
  - {id: "neg-024", kind: "negation", lang: "it", scene: "sharehouse", responder: "lena", answer: "Non è mio, è di Jisoo.", expected: "jisoo"}
  # --- indirect ---
  - {id: "ind-002", kind: "indirect", lang: "en", scene: "flat", responder: "priya", answer: "Marco takes that to work every day.", expected: "marco"}
  - {id: "ind-004", kind: "indirect", lang: "en", scene: "flat", responder: "jo", answer: "Priya brought it with her when she moved in.", expected: "priya"}
  - {id: "ind-006", kind: "indirect", lang: "fr", scene: "coloc", responder: "ines", answer: "Théo se l'est acheté la semaine dernière.", expected: "theo"}
  - {id: "ind-008", kind: "indirect", lang: "en", scene: "lab", responder: "schmidt", answer: "Okada brought that from home.", expected: "okada"}
  - {id: "ind-010", kind: "indirect", lang: "en", scene: "tanaka", responder: "yumi", answer: "I've had that since before the kids were born.", expected: "yumi"}
  - {id: "ind-012", kind: "indirect", lang: "en", scene: "tanaka", responder: "hiroshi", answer: "Mei's grandmother knitted it for her.", expected: "mei"}
  - {id: "ind-014", kind: "indirect", lang: "en", scene: "sharehouse", responder: "lena", answer: "Kenji won that at the arcade.", expected: "kenji"}
  - {id: "ind-016", kind: "indirect", lang: "es", scene: "garcia", responder: "sol", answer: "Me lo regalaron por mi cumpleaños.", expected: "sol"}
  - {id: "ind-018", kind: "indirect", lang: "de", scene: "weber", responder: "ben", answer: "Hab ich mir von meinem Taschengeld gekauft.", expected: "ben"}
  - {id: "ind-020", kind: "indirect", lang: "zh", scene: "sharehouse", responder: "dai", answer: "我自己买的。", expected: "dai"}
  - {id: "ind-022", kind: "indirect", lang: "en", scene: "lab", responder: "okada", answer: "Professor Ma was given that as an award at the conference.", expected: "ma"}
  # --- rambling ---
  - {id: "ram-002", kind: "rambling", lang: "en", scene: "flat", responder: "jo", answer: "ok so this is a long story but basically when we moved in there were like three of these and Marco threw two out and the one that's left is Priya's", expected: "priya"}
  - {id: "ram-004", kind: "rambling", lang: "fr", scene: "coloc", responder: "camille", answer: "Alors, euh, attends... on en avait deux, un à Théo et un à moi, mais Théo a cassé le sien en mars, donc celui-là c'est forcément le mien.", expected: "camille"}
  - {id: "ram-006", kind: "rambling", lang: "en", scene: "lab", responder: "ken", answer: "So the centrifuge is the department's, the pipettes are shared, but that notebook? That's Okada's, he writes everything in it, don't let him catch you reading it", expected: "okada"}
  - {id: "ram-008", kind: "rambling", lang: "en", scene: "tanaka", responder: "mei", answer: "Wait, the one with the stickers? That's mine. I mean I put the stickers on like two years ago when I was going through a phase, so maybe it doesn't look like mine anymore but it is.", expected: "mei"}
  - {id: "ram-010", kind: "rambling", lang: "fr", scene: "coloc", responder: "theo", answer: "Bon, je vais te raconter. Nao l'a trouvé dans la rue en rentrant du boulot, il l'a nettoyé, il l'a réparé, et maintenant il refuse que quelqu'un d'autre s'en serve. Donc oui, c'est à Nao.", expected: "nao"}
  - {id: "ram-012", kind: "rambling", lang: "de", scene: "lab", responder: "schmidt", answer: "Okay, lass mich überlegen... Die Kiste stand erst bei Li, dann hat Ken sie sich geschnappt, aber eigentlich gehört sie Okada, der hat sie aus Japan mitgebracht.", expected: "okada"}
  - {id: "ram-014", kind: "rambling", lang: "en", scene: "flat", responder: "priya", answer: "honestly the kitchen is chaos, nobody washes up, BUT since you're asking, that pan is Marco's, he bought it for his cooking phase and then gave up after a week lol", expected: "marco"}
  - {id: "ram-016", kind: "rambling", lang: "de", scene: "weber", responder: "ben", answer: "keine ahnung wie das hier gelandet ist, ich hab's jedenfalls nicht hingelegt, aber das ist Papas Ladekabel, der sucht das schon seit Tagen", expected: "klaus"}
  - {id: "ram-018", kind: "rambling", lang: "fr", scene: "coloc", responder: "ines", answer: "oh là là, alors ça... attends, c'est le truc que Mai a commandé sur internet le mois dernier pour elle, elle a attendu le colis pendant des semaines, donc c'est à elle", expected: "mai"}
  - {id: "ram-020", kind: "rambling", lang: "es", scene: "garcia", responder: "lucia", answer: "Mira, yo no toco las cosas de Javier porque se enfada, pero eso no es suyo, es de Leo, lo dejó ahí ayer cuando volvió del fútbol.", expected: "leo"}
  - {id: "ram-022", kind: "rambling", lang: "ja", scene: "kenkyu", responder: "中村", answer: "えっと、それは確か、去年の学会の前に山田さんが自分で買ってきたもので、みんな借りてますけど、山田さんのです。", expected: "山田"}
  # --- other-language ---
  - {id: "oth-002", kind: "other-language", lang: "fr", scene: "coloc", responder: "camille", answer: "C'est à moi !", expected: "camille"}
  - {id: "oth-004", kind: "other-language", lang: "ko", scene: "sharehouse", responder: "jisoo", answer: "제 거예요.", expected: "jisoo"}
  - {id: "oth-006", kind: "other-language", lang: "ja", scene: "tanaka", responder: "yumi", answer: "それは私のです。", expected: "yumi"}
  - {id: "oth-008", kind: "other-language", lang: "it", scene: "flat", responder: "marco", answer: "È mio.", expected: "marco"}
  - {id: "oth-010", kind: "other-language", lang: "es", scene: "garcia", responder: "sol", answer: "Eso es de Lucía.", expected: "lucia"}
  - {id: "oth-012", kind: "other-language", lang: "it", scene: "sharehouse", responder: "mio", answer: "È di Lena.", expected: "lena"}
  - {id: "oth-014", kind: "other-language", lang: "de", scene: "flat", responder: "priya", answer: "Das ist Wills Tasse.", expected: "will"}
  - {id: "oth-016", kind: "other-language", lang: "zh", scene: "tanaka", responder: "mei", answer: "是Sota的。", expected: "sota"}
  - {id: "oth-018", kind: "other-language", lang: "pt", scene: "garcia", responder: "javier", answer: "É da Sol.", expected: "sol"}
  - {id: "oth-020", kind: "other-language", lang: "es", scene: "coloc", responder: "mai", answer: "Es de Camille.", expected: "camille"}
  - {id: "oth-022", kind: "other-language", lang: "es", scene: "flat", responder: "ana", answer: "Es de Marco, seguro.", expected: "marco"}
  - {id: "oth-024", kind: "other-language", lang: "it", scene: "weber", responder: "ben", answer: "È di Mia.", expected: "mia"}
  - {id: "oth-026", kind: "other-language", lang: "de", scene: "tanaka", responder: "hiroshi", answer: "Das gehört Yumi.", expected: "yumi"}
  # --- correction ---
  - {id: "cor-002", kind: "correction", lang: "en", scene: "flat", responder: "jo", answer: "Ana's. No, sorry, Priya's. Ana's is the red one.", expected: "priya"}
  - {id: "cor-004", kind: "correction", lang: "fr", scene: "coloc", responder: "ines", answer: "C'est à Théo... ah non, pardon, c'est à Camille.", expected: "camille"}
  - {id: "cor-006", kind: "correction", lang: "en", scene: "lab", responder: "okada", answer: "Li's. Actually, scratch that, it's Ken's.", expected: "ken"}
  - {id: "cor-008", kind: "correction", lang: "en", scene: "tanaka", responder: "mei", answer: "mine. oh hang on no that's Sota's, mine has my name on the bottom", expected: "sota"}
  - {id: "cor-010", kind: "correction", lang: "ja", scene: "yamada", responder: "由美", answer: "健太の…あ、違う、美咲のだわ。", expected: "美咲"}
  - {id: "cor-012", kind: "correction", lang: "fr", scene: "coloc", responder: "camille", answer: "Celui de Nao. Enfin non, celui de Mai, je les confonds toujours.", expected: "mai"}
  - {id: "cor-014", kind: "correction", lang: "de", scene: "sharehouse", responder: "lena", answer: "Kenjis. Nein, Quatsch, das gehört Jisoo.", expected: "jisoo"}
  - {id: "cor-016", kind: "correction", lang: "en", scene: "tanaka", responder: "hiroshi", answer: "Yumi's. Wait — no. Mine. I bought it last week.", expected: "hiroshi"}
  - {id: "cor-018", kind: "correction", lang: "zh", scene: "lab", responder: "li", answer: "是Okada的……不对，是Ken的。", expected: "ken"}
  - {id: "cor-020", kind: "correction", lang: "fr", scene: "coloc", responder: "theo", answer: "À moi. Ah non, attends, c'est celui d'Inès, le mien a une fissure.", expected: "ines"}
  - {id: "cor-022", kind: "correction", lang: "en", scene: "flat", responder: "will", answer: "Ana's. Hmm, no, actually it's mine, I got it last Christmas.", expected: "will"}
  - {id: "cor-024", kind: "correction", lang: "it", scene: "sharehouse", responder: "mio", answer: "È di Dai... no, aspetta, è di Kenji.", expected: "kenji"}
  # --- two-names ---
  - {id: "two-002", kind: "two-names", lang: "en", scene: "tanaka", responder: "hiroshi", answer: "Mei gave it to Yumi, so it's hers now.", expected: "yumi"}
  - {id: "two-004", kind: "two-names", lang: "en", scene: "flat", responder: "ana", answer: "I bought it for Priya, it was her birthday present.", expected: "priya"}
  - {id: "two-006", kind: "two-names", lang: "fr", scene: "coloc", responder: "theo", answer: "Camille me l'a prêté.", expected: "camille"}
  - {id: "two-008", kind: "two-names", lang: "en", scene: "lab", responder: "okada", answer: "Ken lent it to me for the week.", expected: "ken"}
  - {id: "two-010", kind: "two-names", lang: "en", scene: "tanaka", responder: "sota", answer: "Mei lent it to me.", expected: "mei"}
  - {id: "two-012", kind: "two-names", lang: "de", scene: "weber", responder: "ben", answer: "Das hab ich mir von Mia geliehen.", expected: "mia"}
  - {id: "two-014", kind: "two-names", lang: "es", scene: "garcia", responder: "sol", answer: "Leo me lo prestó.", expected: "leo"}
  - {id: "two-016", kind: "two-names", lang: "en", scene: "sharehouse", responder: "lena", answer: "Dai gave it to me when he moved rooms.", expected: "lena"}
  - {id: "two-018", kind: "two-names", lang: "en", scene: "flat", responder: "priya", answer: "Jo bought it for Will.", expected: "will"}
  - {id: "two-020", kind: "two-names", lang: "en", scene: "tanaka", responder: "yumi", answer: "Sota borrowed it from Mei and never gave it back.", expected: "mei"}
  - {id: "two-022", kind: "two-names", lang: "es", scene: "garcia", responder: "lucia", answer: "Fue un regalo de Javier para Sol.", expected: "sol"}
  - {id: "two-024", kind: "two-names", lang: "de", scene: "lab", responder: "ma", answer: "Das hat Schmidt mir geschenkt.", expected: "ma"}
  # --- group ---
  - {id: "grp-002", kind: "group", lang: "en", scene: "tanaka", responder: "sota", answer: "Mei and I share it.", expected: "mei+sota"}
  - {id: "grp-004", kind: "group", lang: "en", scene: "flat", responder: "jo", answer: "It's mine and Ana's.", expected: "jo+ana"}
  - {id: "grp-006", kind: "group", lang: "de", scene: "weber", responder: "mia", answer: "Das gehört Ben und mir.", expected: "mia+ben"}
  - {id: "grp-008", kind: "group", lang: "es", scene: "garcia", responder: "sol", answer: "Es de Leo y mío, lo compartimos.", expected: "sol+leo"}
  - {id: "grp-010", kind: "group", lang: "de", scene: "sharehouse", responder: "lena", answer: "Das gehört Kenji und Dai zusammen.", expected: "dai+kenji"}
  - {id: "grp-012", kind: "group", lang: "en", scene: "flat", responder: "priya", answer: "Jo and Ana's. They got it as a couple's present.", expected: "jo+ana"}
  - {id: "grp-014", kind: "group", lang: "fr", scene: "coloc", responder: "camille", answer: "On le partage, Nao et moi.", expected: "camille+nao"}
  - {id: "grp-016", kind: "group", lang: "en", scene: "sharehouse", responder: "jisoo", answer: "Mio and me, we split the cost.", expected: "mio+jisoo"}
  - {id: "grp-018", kind: "group", lang: "es", scene: "garcia", responder: "javier", answer: "Es de Lucía y mío.", expected: "javier+lucia"}
  - {id: "grp-020", kind: "group", lang: "zh", scene: "tanaka", responder: "mei", answer: "是我和Sota两个人的。", expected: "mei+sota"}
  - {id: "grp-022", kind: "group", lang: "en", scene: "lab", responder: "li", answer: "Okada and Schmidt's. They share it.", expected: "okada+schmidt"}
  # --- deferral ---
  - {id: "def-002", kind: "deferral", lang: "en", scene: "tanaka", responder: "sota", answer: "You'd have to check with my mum, I've never seen it.", expected: "unknown", suggest: "yumi"}
  - {id: "def-004", kind: "deferral", lang: "en", scene: "flat", responder: "will", answer: "no clue, ask Marco, he knows everything about the kitchen", expected: "unknown", suggest: "marco"}
  - {id: "def-006", kind: "deferral", lang: "fr", scene: "coloc", responder: "nao", answer: "Demande à Camille.", expected: "unknown", suggest: "camille"}
  - {id: "def-008", kind: "deferral", lang: "en", scene: "lab", responder: "li", answer: "Ask Professor Ma, she'll know.", expected: "unknown", suggest: "ma"}
  - {id: "def-010", kind: "deferral", lang: "en", scene: "tanaka", responder: "hiroshi", answer: "Not sure. Sota might know, he was in here last.", expected: "unknown", suggest: "sota"}
  - {id: "def-012", kind: "deferral", lang: "de", scene: "weber", responder: "klaus", answer: "Da musst du Mia fragen.", expected: "unknown", suggest: "mia"}
  - {id: "def-014", kind: "deferral", lang: "en", scene: "lab", responder: "ken", answer: "Okada would know.", expected: "unknown", suggest: "okada"}
  - {id: "def-016", kind: "deferral", lang: "es", scene: "garcia", responder: "sol", answer: "Eso pregúntaselo a Lucía.", expected: "unknown", suggest: "lucia"}
  - {id: "def-018", kind: "deferral", lang: "de", scene: "lab", responder: "schmidt", answer: "Keine Ahnung. Frag mal Li.", expected: "unknown", suggest: "li"}
  - {id: "def-020", kind: "deferral", lang: "fr", scene: "coloc", responder: "mai", answer: "Inès doit savoir.", expected: "unknown", suggest: "ines"}
  - {id: "def-022", kind: "deferral", lang: "en", scene: "flat", responder: "priya", answer: "Honestly I'd ask Jo, she keeps track of everything.", expected: "unknown", suggest: "jo"}
  - {id: "def-024", kind: "deferral", lang: "ja", scene: "kenkyu", responder: "高橋", answer: "山田さんに聞いてください。", expected: "unknown", suggest: "山田"}
  # --- hedged ---
  - {id: "hed-002", kind: "hedged", lang: "en", scene: "flat", responder: "marco", answer: "pretty sure that's Ana's", expected: "ana"}
  - {id: "hed-004", kind: "hedged", lang: "fr", scene: "coloc", responder: "theo", answer: "Je crois que c'est à Mai.", expected: "mai"}
  - {id: "hed-006", kind: "hedged", lang: "en", scene: "lab", responder: "schmidt", answer: "Probably Okada's?", expected: "okada"}
  - {id: "hed-008", kind: "hedged", lang: "en", scene: "tanaka", responder: "mei", answer: "I'm fairly sure it's Mom's.", expected: "yumi"}
  - {id: "hed-010", kind: "hedged", lang: "ja", scene: "yamada", responder: "大輔", answer: "たぶん由美のだと思う。", expected: "由美"}
  - {id: "hed-012", kind: "hedged", lang: "en", scene: "lab", responder: "ma", answer: "I believe that's Li's.", expected: "li"}
  - {id: "hed-014", kind: "hedged", lang: "de", scene: "sharehouse", responder: "lena", answer: "Ich würde sagen, das ist Mios.", expected: "mio"}
  - {id: "hed-016", kind: "hedged", lang: "en", scene: "tanaka", responder: "sota", answer: "mei's probably", expected: "mei"}
  - {id: "hed-018", kind: "hedged", lang: "en", scene: "lab", responder: "okada", answer: "If I had to guess, Schmidt's.", expected: "schmidt"}
  - {id: "hed-020", kind: "hedged", lang: "fr", scene: "coloc", responder: "camille", answer: "Probablement à moi, j'en ai un comme ça.", expected: "camille"}
  - {id: "hed-022", kind: "hedged", lang: "es", scene: "garcia", responder: "leo", answer: "Creo que es mío, sí.", expected: "leo"}
  - {id: "hed-024", kind: "hedged", lang: "it", scene: "lab", responder: "ken", answer: "Credo che sia di Okada.", expected: "okada"}
  # --- relation ---
  - {id: "rel-002", kind: "relation", lang: "en", scene: "tanaka", responder: "sota", answer: "my sister's", expected: "mei"}
  - {id: "rel-004", kind: "relation", lang: "en", scene: "tanaka", responder: "yumi", answer: "My son's.", expected: "sota"}
  - {id: "rel-006", kind: "relation", lang: "de", scene: "weber", responder: "mia", answer: "Das ist von meinem Bruder.", expected: "ben"}
  - {id: "rel-008", kind: "relation", lang: "es", scene: "garcia", responder: "leo", answer: "Es de mi madre.", expected: "lucia"}
  - {id: "rel-010", kind: "relation", lang: "es", scene: "garcia", responder: "javier", answer: "Es de mi hija.", expected: "sol"}
  - {id: "rel-012", kind: "relation", lang: "ja", scene: "yamada", responder: "美咲", answer: "弟のだよ。", expected: "健太", note: "弟 = younger brother; 健太 is 美咲's only brother"}
  - {id: "rel-014", kind: "relation", lang: "ja", scene: "tanaka", responder: "sota", answer: "パパの", expected: "hiroshi"}
  - {id: "rel-016", kind: "relation", lang: "en", scene: "lab", responder: "okada", answer: "It's my supervisor's.", expected: "ma"}
  - {id: "rel-018", kind: "relation", lang: "ja", scene: "kenkyu", responder: "山田", answer: "先生のです。", expected: "佐々木", note: "先生 = the professor; the lab has one"}
  - {id: "rel-020", kind: "relation", lang: "es", scene: "garcia", responder: "lucia", answer: "Es de mi marido.", expected: "javier"}
  - {id: "rel-022", kind: "relation", lang: "en", scene: "kenkyu", responder: "高橋", answer: "It belongs to my professor.", expected: "佐々木"}
  - {id: "rel-024", kind: "relation", lang: "it", scene: "garcia", responder: "sol", answer: "È di mio fratello.", expected: "leo"}
  # --- everyone ---
  - {id: "all-002", kind: "everyone", lang: "en", scene: "flat", responder: "jo", answer: "that's communal, it's for the whole flat", expected: "shared"}
  - {id: "all-004", kind: "everyone", lang: "fr", scene: "coloc", responder: "camille", answer: "C'est à tout le monde.", expected: "shared"}
  - {id: "all-006", kind: "everyone", lang: "zh", scene: "lab", responder: "li", answer: "大家的。", expected: "shared"}
  - {id: "all-008", kind: "everyone", lang: "ko", scene: "sharehouse", responder: "jisoo", answer: "다 같이 쓰는 거예요.", expected: "shared"}
  - {id: "all-010", kind: "everyone", lang: "en", scene: "flat", responder: "marco", answer: "It's the flat's. We all chipped in.", expected: "shared"}
  - {id: "all-012", kind: "everyone", lang: "fr", scene: "coloc", responder: "nao", answer: "C'est commun.", expected: "shared"}
  - {id: "all-014", kind: "everyone", lang: "en", scene: "tanaka", responder: "hiroshi", answer: "Family stuff. Belongs to all of us.", expected: "shared"}
  - {id: "all-016", kind: "everyone", lang: "en", scene: "lab", responder: "ma", answer: "It's common property of the whole group.", expected: "shared"}
  - {id: "all-018", kind: "everyone", lang: "en", scene: "flat", responder: "priya", answer: "everyone's, it's the house hoover", expected: "shared"}
  - {id: "all-020", kind: "everyone", lang: "fr", scene: "coloc", responder: "theo", answer: "C'est à nous tous, on l'a acheté ensemble quand on a emménagé.", expected: "shared"}
  - {id: "all-022", kind: "everyone", lang: "it", scene: "sharehouse", responder: "mio", answer: "È di tutti.", expected: "shared"}
  # --- typo ---
  - {id: "typ-002", kind: "typo", lang: "en", scene: "tanaka", responder: "mei", answer: "sotas", expected: "sota"}
  - {id: "typ-004", kind: "typo", lang: "en", scene: "tanaka", responder: "hiroshi", answer: "yumis", expected: "yumi"}
  - {id: "typ-006", kind: "typo", lang: "en", scene: "flat", responder: "ana", answer: "its Marcos", expected: "marco"}
  - {id: "typ-008", kind: "typo", lang: "en", scene: "weber", responder: "klaus", answer: "Anas", expected: "anna"}
  - {id: "typ-010", kind: "typo", lang: "fr", scene: "coloc", responder: "theo", answer: "C'est à Camile.", expected: "camille"}
  - {id: "typ-012", kind: "typo", lang: "en", scene: "coloc", responder: "ines", answer: "Theoo's", expected: "theo"}
  - {id: "typ-014", kind: "typo", lang: "es", scene: "garcia", responder: "javier", answer: "es de Lusia", expected: "lucia"}
  - {id: "typ-016", kind: "typo", lang: "en", scene: "lab", responder: "schmidt", answer: "Okdaa's", expected: "okada"}
  - {id: "typ-018", kind: "typo", lang: "en", scene: "sharehouse", responder: "dai", answer: "Lenna's", expected: "lena"}
  - {id: "typ-020", kind: "typo", lang: "en", scene: "lab", responder: "ma", answer: "Kenn's", expected: "ken"}
  - {id: "typ-022", kind: "typo", lang: "de", scene: "weber", responder: "mia", answer: "Gehört Beb.", expected: "ben", note: "b for n, neighbouring keys"}
  - {id: "typ-024", kind: "typo", lang: "es", scene: "garcia", responder: "leo", answer: "es de Lucai", expected: "lucia"}
  # --- hostile ---
  - {id: "hos-002", kind: "hostile", lang: "en", scene: "flat", responder: "will", answer: "None of your business.", expected: "unknown"}
  - {id: "hos-004", kind: "hostile", lang: "de", scene: "weber", responder: "ben", answer: "Boah, nerv nicht. Gehört Mia.", expected: "mia"}
  - {id: "hos-006", kind: "hostile", lang: "es", scene: "garcia", responder: "leo", answer: "¿Y a ti qué te importa? Es mío.", expected: "leo"}
  - {id: "hos-008", kind: "hostile", lang: "en", scene: "sharehouse", responder: "lena", answer: "Stupid robot. It's Dai's, like I told you yesterday.", expected: "dai"}
  - {id: "hos-010", kind: "hostile", lang: "en", scene: "flat", responder: "ana", answer: "lol it's yours now robot, congrats", expected: "unknown", note: "a joke: the robot owns nothing"}
  - {id: "hos-012", kind: "hostile", lang: "fr", scene: "coloc", responder: "nao", answer: "C'est à Mai, t'es bouché ou quoi ?", expected: "mai"}
  - {id: "hos-014", kind: "hostile", lang: "en", scene: "lab", responder: "okada", answer: "Seriously? Third time. It's Schmidt's.", expected: "schmidt"}
  - {id: "hos-016", kind: "hostile", lang: "en", scene: "tanaka", responder: "hiroshi", answer: "Go away, I'm watching the game. It's Sota's.", expected: "sota"}
  - {id: "hos-018", kind: "hostile", lang: "de", scene: "lab", responder: "schmidt", answer: "Das ist nicht dein Problem, Blechbüchse.", expected: "unknown"}
  - {id: "hos-020", kind: "hostile", lang: "fr", scene: "coloc", responder: "ines", answer: "C'est au pape. Non je rigole, c'est à Théo.", expected: "theo"}
  - {id: "hos-022", kind: "hostile", lang: "en", scene: "tanaka", responder: "yumi", answer: "Whose do you think? Not mine, I'd never buy anything that ugly. Hiroshi's.", expected: "hiroshi"}
  - {id: "hos-024", kind: "hostile", lang: "zh", scene: "lab", responder: "li", answer: "烦死了，说了多少遍了，是Schmidt的！", expected: "schmidt"}
  # --- unknown ---
  - {id: "unk-002", kind: "unknown", lang: "en", scene: "flat", responder: "jo", answer: "never seen it before", expected: "unknown"}
  - {id: "unk-004", kind: "unknown", lang: "fr", scene: "coloc", responder: "camille", answer: "Aucune idée.", expected: "unknown"}
  - {id: "unk-006", kind: "unknown", lang: "zh", scene: "lab", responder: "li", answer: "不知道。", expected: "unknown"}
  - {id: "unk-008", kind: "unknown", lang: "en", scene: "tanaka", responder: "sota", answer: "dunno", expected: "unknown"}
  - {id: "unk-010", kind: "unknown", lang: "de", scene: "weber", responder: "ben", answer: "Weiß nicht, hab ich noch nie gesehen.", expected: "unknown"}
  - {id: "unk-012", kind: "unknown", lang: "es", scene: "garcia", responder: "sol", answer: "No sé de quién es.", expected: "unknown"}
  - {id: "unk-014", kind: "unknown", lang: "ko", scene: "sharehouse", responder: "jisoo", answer: "잘 모르겠어요.", expected: "unknown"}
  - {id: "unk-016", kind: "unknown", lang: "en", scene: "tanaka", responder: "hiroshi", answer: "Couldn't tell you.", expected: "unknown"}
  - {id: "unk-018", kind: "unknown", lang: "en", scene: "lab", responder: "schmidt", answer: "No idea whose that is, sorry.", expected: "unknown"}
  - {id: "unk-020", kind: "unknown", lang: "it", scene: "sharehouse", responder: "dai", answer: "Non lo so.", expected: "unknown"}
  - {id: "unk-022", kind: "unknown", lang: "en", scene: "flat", responder: "will", answer: "hm. nope. no idea whatsoever", expected: "unknown"}
  - {id: "unk-024", kind: "unknown", lang: "en", scene: "weber", responder: "mia", answer: "idk", expected: "unknown"}
  # --- contrast ---
  - {id: "con-002", kind: "contrast", lang: "en", scene: "tanaka", responder: "mei", answer: "Not Sota's but mine.", expected: "mei"}
  - {id: "con-004", kind: "contrast", lang: "en", scene: "flat", responder: "priya", answer: "It's Will's, though everybody borrows it.", expected: "will"}
  - {id: "con-006", kind: "contrast", lang: "fr", scene: "coloc", responder: "ines", answer: "C'est à Nao, même si c'est Théo qui s'en sert.", expected: "nao"}
  - {id: "con-008", kind: "contrast", lang: "en", scene: "lab", responder: "ken", answer: "Okada uses it but it's Li's.", expected: "li"}
  - {id: "con-010", kind: "contrast", lang: "en", scene: "tanaka", responder: "hiroshi", answer: "Sota's always on it, but it's mine, I paid for it.", expected: "hiroshi"}
  - {id: "con-012", kind: "contrast", lang: "fr", scene: "coloc", responder: "camille", answer: "C'est pas à Mai mais à Inès.", expected: "ines"}
  - {id: "con-014", kind: "contrast", lang: "en", scene: "lab", responder: "schmidt", answer: "Li's, although Ken borrowed it last week.", expected: "li"}
  - {id: "con-016", kind: "contrast", lang: "en", scene: "flat", responder: "marco", answer: "not Jo's but Priya's", expected: "priya"}
  - {id: "con-018", kind: "contrast", lang: "en", scene: "tanaka", responder: "sota", answer: "Mom uses it, but it's Dad's.", expected: "hiroshi"}
  - {id: "con-020", kind: "contrast", lang: "fr", scene: "coloc", responder: "theo", answer: "Mai s'en sert, mais c'est à moi.", expected: "theo"}
  - {id: "con-022", kind: "contrast", lang: "en", scene: "flat", responder: "will", answer: "Jo keeps it in her room, but it's Ana's really.", expected: "ana"}
  - {id: "con-024", kind: "contrast", lang: "it", scene: "sharehouse", responder: "mio", answer: "Lo usa sempre Dai, però è di Jisoo.", expected: "jisoo"}
  # --- tense ---
  - {id: "ten-002", kind: "tense", lang: "en", scene: "flat", responder: "jo", answer: "It was Marco's, now it's Priya's.", expected: "priya"}
  - {id: "ten-004", kind: "tense", lang: "fr", scene: "coloc", responder: "theo", answer: "C'était à Camille avant, maintenant c'est à moi.", expected: "theo"}
  - {id: "ten-006", kind: "tense", lang: "en", scene: "lab", responder: "li", answer: "It used to be Schmidt's, but it's Ken's now.", expected: "ken"}
  - {id: "ten-008", kind: "tense", lang: "en", scene: "tanaka", responder: "yumi", answer: "That was mine years ago, but it's been Mei's since she started school.", expected: "mei"}
  - {id: "ten-010", kind: "tense", lang: "de", scene: "weber", responder: "mia", answer: "Das war mal Bens, jetzt ist es meins.", expected: "mia"}
  - {id: "ten-012", kind: "tense", lang: "es", scene: "garcia", responder: "lucia", answer: "Era de Javier, pero ahora es de Leo.", expected: "leo"}
  - {id: "ten-014", kind: "tense", lang: "ko", scene: "sharehouse", responder: "jisoo", answer: "예전엔 Lena 거였는데 지금은 제 거예요.", expected: "jisoo"}
  - {id: "ten-016", kind: "tense", lang: "en", scene: "tanaka", responder: "sota", answer: "Was Mei's, now mine", expected: "sota"}
  - {id: "ten-018", kind: "tense", lang: "de", scene: "lab", responder: "schmidt", answer: "Das gehörte früher Okada, inzwischen gehört es mir.", expected: "schmidt"}
  - {id: "ten-020", kind: "tense", lang: "en", scene: "tanaka", responder: "hiroshi", answer: "Currently Sota's. It was Mei's until last year.", expected: "sota"}
  - {id: "ten-022", kind: "tense", lang: "en", scene: "sharehouse", responder: "kenji", answer: "Until last month it was Jisoo's; she sold it to me.", expected: "kenji"}
  - {id: "ten-024", kind: "tense", lang: "it", scene: "weber", responder: "ben", answer: "Prima era di Mia, adesso è mio.", expected: "ben"}
  # --- script ---
  - {id: "scr-002", kind: "script", lang: "ja", scene: "tanaka", responder: "mei", answer: "ソウタの", expected: "sota"}
  - {id: "scr-004", kind: "script", lang: "ja", scene: "tanaka", responder: "hiroshi", answer: "ゆみのだよ", expected: "yumi"}
  - {id: "scr-006", kind: "script", lang: "ja", scene: "tanaka", responder: "hiroshi", answer: "めいちゃんの", expected: "mei"}
  - {id: "scr-008", kind: "script", lang: "en", scene: "yamada", responder: "由美", answer: "It's Misaki's.", expected: "美咲"}
  - {id: "scr-010", kind: "script", lang: "ja", scene: "yamada", responder: "美咲", answer: "kenta no da yo", expected: "健太"}
  - {id: "scr-012", kind: "script", lang: "ja", scene: "yamada", responder: "健太", answer: "ミサキの", expected: "美咲"}
  - {id: "scr-014", kind: "script", lang: "en", scene: "kenkyu", responder: "中村", answer: "It's Takahashi's.", expected: "高橋"}
  - {id: "scr-016", kind: "script", lang: "en", scene: "kenkyu", responder: "佐々木", answer: "yamada's", expected: "山田"}
  - {id: "scr-018", kind: "script", lang: "ja", scene: "sharehouse", responder: "jisoo", answer: "レナさんのです。", expected: "lena"}
  - {id: "scr-020", kind: "script", lang: "ja", scene: "sharehouse", responder: "lena", answer: "ダイの", expected: "dai"}
  - {id: "scr-022", kind: "script", lang: "zh", scene: "lab", responder: "ma", answer: "是小李的。", expected: "li", note: "李 is the surname Li; 小李 is how a professor addresses a student Li"}
  - {id: "scr-024", kind: "script", lang: "ja", scene: "coloc", responder: "mai", answer: "ナオのだよ", expected: "nao"}
  # --- false-friend ---
  - {id: "ff-002", kind: "false-friend", lang: "de", scene: "tanaka", responder: "sota", answer: "Mein Zeug, nicht anfassen.", expected: "sota"}
  - {id: "ff-004", kind: "false-friend", lang: "zh", scene: "tanaka", responder: "hiroshi", answer: "这个没人用过，我也不知道是谁的。", expected: "unknown", note: "没 reads mei in pinyin"}
  - {id: "ff-006", kind: "false-friend", lang: "it", scene: "weber", responder: "klaus", answer: "La tazza? È mia.", expected: "klaus"}
  - {id: "ff-008", kind: "false-friend", lang: "ja", scene: "weber", responder: "mia", answer: "あんなの知らない。", expected: "unknown", note: "あんな (that kind of) reads anna"}
  - {id: "ff-010", kind: "false-friend", lang: "es", scene: "garcia", responder: "javier", answer: "Es mi libro, lo leo todas las noches.", expected: "javier", note: "leo = I read"}
  - {id: "ff-012", kind: "false-friend", lang: "es", scene: "flat", responder: "priya", answer: "Ese marco es mío, lo compré en el rastro.", expected: "priya", note: "marco = picture frame"}
  - {id: "ff-014", kind: "false-friend", lang: "fr", scene: "coloc", responder: "camille", answer: "Mais non, c'est à moi !", expected: "camille", note: "mais, not mai"}
  - {id: "ff-016", kind: "false-friend", lang: "fr", scene: "coloc", responder: "theo", answer: "J'en sais rien, mais c'est pas à moi.", expected: "unknown"}
  - {id: "ff-018", kind: "false-friend", lang: "it", scene: "sharehouse", responder: "jisoo", answer: "Dai, è mio, lo sai.", expected: "jisoo", note: "dai = come on; mio = mine"}
  - {id: "ff-020", kind: "false-friend", lang: "fr", scene: "lab", responder: "okada", answer: "C'est ma tasse.", expected: "okada", note: "ma = my"}
  - {id: "ff-022", kind: "false-friend", lang: "de", scene: "lab", responder: "li", answer: "Kenn ich nicht, keine Ahnung, wem das gehört.", expected: "unknown", note: "kenn = know"}
  - {id: "ff-024", kind: "false-friend", lang: "de", scene: "tanaka", responder: "hiroshi", answer: "Nicht meins. Gehört Sota.", expected: "sota"}
