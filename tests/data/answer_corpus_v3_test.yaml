# Answer corpus v3, test half only: held-out answers to "whose is this?".
# Written without reading the parser; scored once, at the end. See answer_corpus_v3.md.
scenes:
  ishikawa:
    household: family
    owners:
    - takeshi
    - emi
    - rin
    - sora
    relations:
      takeshi:
        wife: emi
        daughter: rin
        son: sora
      emi:
        husband: takeshi
        daughter: rin
        son: sora
      rin:
        father: takeshi
        mother: emi
        brother: sora
      sora:
        father: takeshi
        mother: emi
        sister: rin
    groups:
    - takeshi+emi
    - rin+sora
  hoffmann:
    household: family
    owners:
    - jens
    - heike
    - lotta
    - till
    relations:
      jens:
        wife: heike
        daughter: lotta
        son: till
      heike:
        husband: jens
        daughter: lotta
        son: till
      lotta:
        father: jens
        mother: heike
        brother: till
      till:
        father: jens
        mother: heike
        sister: lotta
    groups:
    - jens+heike
    - lotta+till
  moreno:
    household: family
    owners:
    - diego
    - rosa
    - pablo
    - luz
    relations:
      diego:
        wife: rosa
        son: pablo
        daughter: luz
      rosa:
        husband: diego
        son: pablo
        daughter: luz
      pablo:
        father: diego
        mother: rosa
        sister: luz
      luz:
        father: diego
        mother: rosa
        brother: pablo
    groups:
    - diego+rosa
  matsumoto:
    household: family
    owners:
    - 誠
    - 恵子
    - 翔太
    - 葵
    relations:
      誠:
        wife: 恵子
        son: 翔太
        daughter: 葵
      恵子:
        husband: 誠
        son: 翔太
        daughter: 葵
      翔太:
        father: 誠
        mother: 恵子
        sister: 葵
      葵:
        father: 誠
        mother: 恵子
        brother: 翔太
  sato:
    household: grandparents
    owners:
    - isamu
    - fumiko
    - kai
    - hina
    relations:
      isamu:
        wife: fumiko
        grandson: kai
        granddaughter: hina
      fumiko:
        husband: isamu
        grandson: kai
        granddaughter: hina
      kai:
        grandfather: isamu
        grandmother: fumiko
        sister: hina
      hina:
        grandfather: isamu
        grandmother: fumiko
        brother: kai
  bianchi:
    household: grandparents
    owners:
    - carlo
    - franca
    - giulia
    - matteo
    relations:
      carlo:
        wife: franca
        granddaughter: giulia
        grandson: matteo
      franca:
        husband: carlo
        granddaughter: giulia
        grandson: matteo
      giulia:
        grandfather: carlo
        grandmother: franca
        brother: matteo
      matteo:
        grandfather: carlo
        grandmother: franca
        sister: giulia
  wg:
    household: flat
    owners:
    - ola
    - can
    - tea
    - malte
    - pilar
  tokyo:
    household: flat
    owners:
    - mina
    - ryo
    - jan
    - 유나
    - aki
  lyon:
    household: flat
    owners:
    - margaux
    - bastien
    - sami
    - jade
    - louis
  biolab:
    household: lab
    owners:
    - berg
    - sim
    - lei
    - rui
    - sei
    relations:
      sim:
        professor: berg
        supervisor: berg
      lei:
        professor: berg
        supervisor: berg
      rui:
        professor: berg
        supervisor: berg
      sei:
        professor: berg
        supervisor: berg
  cnlab:
    household: lab
    owners:
    - 周
    - 王伟
    - 陈静
    - 刘洋
    relations:
      王伟:
        professor: 周
        supervisor: 周
      陈静:
        professor: 周
        supervisor: 周
      刘洋:
        professor: 周
        supervisor: 周
  seoul:
    household: office
    owners:
    - 서연
    - 도윤
    - 지민
    - 하준
    relations:
      도윤:
        boss: 서연
        manager: 서연
      지민:
        boss: 서연
        manager: 서연
      하준:
        boss: 서연
        manager: 서연
  london:
    household: office
    owners:
    - bill
    - sue
    - frank
    - joy
    - rob
    relations:
      bill:
        boss: frank
        manager: frank
      sue:
        boss: frank
        manager: frank
      joy:
        boss: frank
        manager: frank
      rob:
        boss: frank
        manager: frank
cases:
- id: v3-plain-001
  kind: plain
  lang: en
  scene: london
  responder: sue
  answer: It's Rob's.
  expected: rob
- id: v3-plain-002
  kind: plain
  lang: ja
  scene: matsumoto
  responder: 誠
  answer: 葵のだよ。
  expected: 葵
- id: v3-plain-003
  kind: plain
  lang: de
  scene: hoffmann
  responder: heike
  answer: Das gehört Lotta.
  expected: lotta
- id: v3-plain-004
  kind: plain
  lang: fr
  scene: lyon
  responder: jade
  answer: C'est à Bastien.
  expected: bastien
- id: v3-plain-005
  kind: plain
  lang: es
  scene: moreno
  responder: rosa
  answer: Es de Pablo.
  expected: pablo
- id: v3-plain-006
  kind: plain
  lang: zh
  scene: cnlab
  responder: 刘洋
  answer: 这是陈静的。
  expected: 陈静
- id: v3-plain-007
  kind: plain
  lang: en
  scene: wg
  responder: malte
  answer: mine
  expected: malte
- id: v3-plain-008
  kind: plain
  lang: ko
  scene: seoul
  responder: 도윤
  answer: 지민 씨 거예요.
  expected: 지민
- id: v3-plain-009
  kind: plain
  lang: it
  scene: bianchi
  responder: franca
  answer: È di Matteo.
  expected: matteo
- id: v3-plain-010
  kind: plain
  lang: pt
  scene: biolab
  responder: rui
  answer: É meu.
  expected: rui
- id: v3-plain-011
  kind: plain
  lang: en
  scene: tokyo
  responder: ryo
  answer: aki's
  expected: aki
- id: v3-plain-012
  kind: plain
  lang: en
  scene: london
  responder: joy
  answer: That one's Frank's 👍
  expected: frank
- id: v3-plain-013
  kind: plain
  lang: de
  scene: wg
  responder: pilar
  answer: Meins.
  expected: pilar
- id: v3-plain-014
  kind: plain
  lang: ja
  scene: matsumoto
  responder: 翔太
  answer: 僕のです
  expected: 翔太
- id: v3-plain-015
  kind: plain
  lang: en
  scene: biolab
  responder: berg
  answer: Lei's.
  expected: lei
- id: v3-plain-016
  kind: plain
  lang: fr
  scene: lyon
  responder: sami
  answer: Il est à moi.
  expected: sami
- id: v3-plain-017
  kind: plain
  lang: es
  scene: moreno
  responder: pablo
  answer: De Luz
  expected: luz
- id: v3-plain-018
  kind: plain
  lang: zh
  scene: cnlab
  responder: 周
  answer: 王伟的
  expected: 王伟
- id: v3-negation-001
  kind: negation
  lang: en
  scene: ishikawa
  responder: rin
  answer: Not mine, it's Sora's.
  expected: sora
- id: v3-negation-002
  kind: negation
  lang: en
  scene: london
  responder: bill
  answer: Definitely not Sue's. That's Joy's.
  expected: joy
- id: v3-negation-003
  kind: negation
  lang: de
  scene: hoffmann
  responder: till
  answer: Nee, das ist nicht meins, das ist Lottas.
  expected: lotta
- id: v3-negation-004
  kind: negation
  lang: fr
  scene: lyon
  responder: sami
  answer: Non, ce n'est pas à moi.
  expected: unknown
- id: v3-negation-005
  kind: negation
  lang: es
  scene: moreno
  responder: luz
  answer: No es mío, es de mi hermano.
  expected: pablo
- id: v3-negation-006
  kind: negation
  lang: zh
  scene: cnlab
  responder: 王伟
  answer: 不是我的，是刘洋的。
  expected: 刘洋
- id: v3-negation-007
  kind: negation
  lang: ja
  scene: sato
  responder: hina
  answer: 私のじゃないよ。おじいちゃんの。
  expected: isamu
- id: v3-negation-008
  kind: negation
  lang: en
  scene: wg
  responder: ola
  answer: Not Can's, not mine either — no clue.
  expected: unknown
- id: v3-negation-009
  kind: negation
  lang: it
  scene: bianchi
  responder: giulia
  answer: No, non è di Matteo. È del nonno.
  expected: carlo
- id: v3-negation-010
  kind: negation
  lang: ko
  scene: seoul
  responder: 하준
  answer: 제 거 아니에요. 도윤 씨 거예요.
  expected: 도윤
- id: v3-negation-011
  kind: negation
  lang: en
  scene: biolab
  responder: sim
  answer: That's not Rui's, it's Sei's.
  expected: sei
- id: v3-negation-012
  kind: negation
  lang: de
  scene: wg
  responder: malte
  answer: Gehört weder mir noch Tea.
  expected: unknown
- id: v3-negation-013
  kind: negation
  lang: es
  scene: moreno
  responder: diego
  answer: Eso no es ni de Rosa ni mío, es de Luz.
  expected: luz
- id: v3-negation-014
  kind: negation
  lang: pt
  scene: biolab
  responder: rui
  answer: Não é meu, é da Lei.
  expected: lei
- id: v3-negation-015
  kind: negation
  lang: en
  scene: tokyo
  responder: mina
  answer: Nope. Not Jan's. Ryo's.
  expected: ryo
- id: v3-negation-016
  kind: negation
  lang: fr
  scene: lyon
  responder: margaux
  answer: Pas à moi, non. C'est celui de Louis.
  expected: louis
- id: v3-negation-017
  kind: negation
  lang: ja
  scene: matsumoto
  responder: 葵
  answer: 翔太のじゃないです。お父さんのです。
  expected: 誠
- id: v3-indirect-001
  kind: indirect
  lang: en
  scene: ishikawa
  responder: takeshi
  answer: Rin got that for her birthday last year.
  expected: rin
- id: v3-indirect-002
  kind: indirect
  lang: en
  scene: london
  responder: sue
  answer: Came free with my phone contract.
  expected: sue
- id: v3-indirect-003
  kind: indirect
  lang: de
  scene: hoffmann
  responder: heike
  answer: Das hat sich Till letzte Woche von seinem Taschengeld gekauft.
  expected: till
- id: v3-indirect-004
  kind: indirect
  lang: fr
  scene: lyon
  responder: jade
  answer: Sami l'a gagné à un tournoi de pétanque, il en est très fier.
  expected: sami
- id: v3-indirect-005
  kind: indirect
  lang: es
  scene: moreno
  responder: pablo
  answer: Se lo regalaron a Luz por su cumpleaños.
  expected: luz
- id: v3-indirect-006
  kind: indirect
  lang: zh
  scene: cnlab
  responder: 陈静
  answer: 我自己花钱买的。
  expected: 陈静
- id: v3-indirect-007
  kind: indirect
  lang: ja
  scene: matsumoto
  responder: 恵子
  answer: それは葵がお年玉で自分のために買ったの。
  expected: 葵
- id: v3-indirect-008
  kind: indirect
  lang: en
  scene: wg
  responder: can
  answer: I built that shelf myself, out of old pallets.
  expected: can
- id: v3-indirect-009
  kind: indirect
  lang: ko
  scene: seoul
  responder: 지민
  answer: 제가 생일 선물로 받은 거예요.
  expected: 지민
- id: v3-indirect-010
  kind: indirect
  lang: it
  scene: bianchi
  responder: carlo
  answer: L'ha vinto Giulia alla lotteria della parrocchia.
  expected: giulia
- id: v3-indirect-011
  kind: indirect
  lang: en
  scene: biolab
  responder: lei
  answer: Sim brought it from home, it's got his name tape on the bottom.
  expected: sim
- id: v3-indirect-012
  kind: indirect
  lang: en
  scene: tokyo
  responder: jan
  answer: aki won it at the game center, she's super proud of it
  expected: aki
- id: v3-indirect-013
  kind: indirect
  lang: de
  scene: wg
  responder: tea
  answer: Hab ich mir zum Geburtstag gewünscht und auch bekommen 😄
  expected: tea
- id: v3-indirect-014
  kind: indirect
  lang: es
  scene: moreno
  responder: rosa
  answer: Lo compró Diego con su primer sueldo y no deja que nadie lo toque.
  expected: diego
- id: v3-indirect-015
  kind: indirect
  lang: ja
  scene: ishikawa
  responder: sora
  answer: それ、姉ちゃんがバイト代で買ったやつ。
  expected: rin
- id: v3-indirect-016
  kind: indirect
  lang: zh
  scene: cnlab
  responder: 王伟
  answer: 那是刘洋过生日的时候他女朋友送给他的。
  expected: 刘洋
- id: v3-rambling-001
  kind: rambling
  lang: en
  scene: ishikawa
  responder: emi
  answer: Oh goodness, where to begin. The blue umbrella by the door is Takeshi's, the little one with
    frogs used to be Sora's when he was small but we gave that away years ago, and this one, the one you're
    holding, that's Rin's, she bought it at the station when it poured last June.
  expected: rin
- id: v3-rambling-002
  kind: rambling
  lang: en
  scene: london
  responder: frank
  answer: Right, so, we had a clear-out in March and half the mugs went to the charity shop, Bill kept
    complaining about it for weeks, anyway the one with the cactus on it survived, and that's Joy's, she'd
    kill me if it went missing.
  expected: joy
- id: v3-rambling-003
  kind: rambling
  lang: de
  scene: hoffmann
  responder: jens
  answer: Also, die Bohrmaschine im Keller gehört eigentlich dem Nachbarn, die hab ich mir nur geliehen,
    und die Verlängerungskabel liegen da schon ewig, aber das hier, das Ladekabel, das gehört Heike, die
    sucht es seit Tagen.
  expected: heike
- id: v3-rambling-004
  kind: rambling
  lang: fr
  scene: lyon
  responder: bastien
  answer: Alors, c'est compliqué. Au début on pensait que c'était à Jade, parce qu'elle a le même, mais
    en fait elle a retrouvé le sien dans son sac. Donc celui-là, c'est celui de Louis, il l'avait oublié
    sur le canapé.
  expected: louis
- id: v3-rambling-005
  kind: rambling
  lang: es
  scene: moreno
  responder: luz
  answer: Mira, el cargador blanco es de mamá, el negro lo usamos todos, y esa funda con pegatinas, la
    que tienes en la mano, es de Pablo, que se la compró en el mercadillo el domingo.
  expected: pablo
- id: v3-rambling-006
  kind: rambling
  lang: zh
  scene: cnlab
  responder: 周
  answer: 这个嘛，实验室里有好几个差不多的杯子，有的是以前毕业的学生留下的，一直没人要。不过这个上面贴了小熊贴纸的，是王伟的，他每天都拿它喝咖啡。
  expected: 王伟
- id: v3-rambling-007
  kind: rambling
  lang: ja
  scene: sato
  responder: fumiko
  answer: あらまあ、それねえ。去年の夏にみんなで温泉に行ったでしょう、あの時にヒナが…いや、違うわ、それはカイが射的で当てたのよ。ずっと机の上に飾ってたもの。
  expected: kai
- id: v3-rambling-008
  kind: rambling
  lang: en
  scene: wg
  responder: pilar
  answer: ok so basically when Malte moved in he brought like four of these, and Ola said they were ugly,
    and then we had that party and three broke, and the survivor went to Tea because she actually liked
    it, so it's hers now, Malte doesn't care
  expected: tea
- id: v3-rambling-009
  kind: rambling
  lang: en
  scene: biolab
  responder: rui
  answer: Long story. Professor Berg ordered a batch of these for the lab in 2019, but this particular
    one isn't from that batch. Lei bought it herself on a conference trip because the lab ones kept leaking.
    It's hers.
  expected: lei
- id: v3-rambling-010
  kind: rambling
  lang: it
  scene: bianchi
  responder: franca
  answer: Guarda, in questa casa ci sono occhiali dappertutto, quelli di Carlo, i miei da lettura, quelli
    da sole dei ragazzi... questi con la montatura rossa però sono di Giulia, li ha presi dall'ottico
    la settimana scorsa.
  expected: giulia
- id: v3-rambling-011
  kind: rambling
  lang: de
  scene: wg
  responder: ola
  answer: Puh. Also der Kühlschrank ist voll mit Sachen von allen, die Hafermilch ist von Pilar, das Bier
    gehört keinem so richtig, aber dieses Glas Pesto hier, das ist von Can, der macht das selber.
  expected: can
- id: v3-rambling-012
  kind: rambling
  lang: ko
  scene: seoul
  responder: 서연
  answer: 아 그거요? 지난번 워크숍 때 다들 비슷한 텀블러를 받았는데, 이건 색깔이 달라요. 도윤 씨가 따로 산 거라서 도윤 씨 거예요.
  expected: 도윤
- id: v3-rambling-013
  kind: rambling
  lang: en
  scene: tokyo
  responder: ryo
  answer: hmm so the rice cooker belongs to the house, it came with the place, the kettle is mina's I
    think, but this thing, the waffle maker? that's 100% jan's, he made waffles at 2am like every weekend
  expected: jan
- id: v3-rambling-014
  kind: rambling
  lang: es
  scene: moreno
  responder: diego
  answer: Pues mira, esa caja de herramientas estuvo años en el garaje de mi suegro, luego nos la dio
    cuando se mudó a la residencia, y al final Rosa se la quedó porque es la única que la usa de verdad.
    Así que es de Rosa.
  expected: rosa
- id: v3-rambling-015
  kind: rambling
  lang: fr
  scene: lyon
  responder: margaux
  answer: Ah ça ! Il y a deux ans on a fait un vide-grenier, Sami voulait tout vendre, Bastien voulait
    tout garder, bref, on s'est disputés pendant une heure. Et ce truc-là, personne n'en voulait sauf
    Jade, alors elle l'a gardé, c'est le sien depuis.
  expected: jade
- id: v3-rambling-016
  kind: rambling
  lang: ja
  scene: tokyo
  responder: mina
  answer: えーとね、先月の鍋パーティーの時に色々持ち寄ったじゃない？ 土鍋はリョウくんので、カセットコンロは家のもの。で、そのおたまは私が百均で買ったやつだから、私のです。
  expected: mina
- id: v3-other-language-001
  kind: other-language
  lang: de
  scene: hoffmann
  responder: lotta
  answer: Das ist meins!
  expected: lotta
- id: v3-other-language-002
  kind: other-language
  lang: fr
  scene: lyon
  responder: louis
  answer: C'est à moi, ça.
  expected: louis
- id: v3-other-language-003
  kind: other-language
  lang: es
  scene: moreno
  responder: pablo
  answer: Es mío, no lo toques.
  expected: pablo
- id: v3-other-language-004
  kind: other-language
  lang: zh
  scene: cnlab
  responder: 刘洋
  answer: 是我的。
  expected: 刘洋
- id: v3-other-language-005
  kind: other-language
  lang: ja
  scene: ishikawa
  responder: sora
  answer: それ、俺の。
  expected: sora
- id: v3-other-language-006
  kind: other-language
  lang: ko
  scene: seoul
  responder: 하준
  answer: 제 거예요.
  expected: 하준
- id: v3-other-language-007
  kind: other-language
  lang: it
  scene: bianchi
  responder: matteo
  answer: È mio, nonna!
  expected: matteo
- id: v3-other-language-008
  kind: other-language
  lang: pt
  scene: biolab
  responder: rui
  answer: Isso é meu, pode deixar aí.
  expected: rui
- id: v3-other-language-009
  kind: other-language
  lang: de
  scene: wg
  responder: malte
  answer: Gehört mir.
  expected: malte
- id: v3-other-language-010
  kind: other-language
  lang: fr
  scene: lyon
  responder: margaux
  answer: C'est celui de Jade.
  expected: jade
- id: v3-other-language-011
  kind: other-language
  lang: es
  scene: moreno
  responder: luz
  answer: Eso es mío, me lo compré yo.
  expected: luz
- id: v3-other-language-012
  kind: other-language
  lang: zh
  scene: cnlab
  responder: 陈静
  answer: 这是周老师的。
  expected: 周
- id: v3-other-language-013
  kind: other-language
  lang: ja
  scene: matsumoto
  responder: 葵
  answer: あたしのだよー
  expected: 葵
- id: v3-other-language-014
  kind: other-language
  lang: ko
  scene: seoul
  responder: 지민
  answer: 서연 팀장님 거예요.
  expected: 서연
- id: v3-other-language-015
  kind: other-language
  lang: it
  scene: bianchi
  responder: giulia
  answer: Sono miei, quegli auricolari.
  expected: giulia
- id: v3-other-language-016
  kind: other-language
  lang: pt
  scene: biolab
  responder: sei
  answer: É do Rui.
  expected: rui
- id: v3-other-language-017
  kind: other-language
  lang: de
  scene: hoffmann
  responder: jens
  answer: Das ist meiner, der Schlüssel.
  expected: jens
- id: v3-other-language-018
  kind: other-language
  lang: fr
  scene: lyon
  responder: bastien
  answer: C'est le mien, t'inquiète.
  expected: bastien
- id: v3-other-language-019
  kind: other-language
  lang: es
  scene: wg
  responder: pilar
  answer: Es mía, la taza.
  expected: pilar
- id: v3-correction-001
  kind: correction
  lang: en
  scene: ishikawa
  responder: sora
  answer: It's Dad's — oh wait, no, Mum's. Dad's is the black one.
  expected: emi
- id: v3-correction-002
  kind: correction
  lang: en
  scene: london
  responder: joy
  answer: Bill's. Sorry, no, Rob's. Bill has the grey one.
  expected: rob
- id: v3-correction-003
  kind: correction
  lang: de
  scene: hoffmann
  responder: heike
  answer: Das gehört Jens, äh, nee, Quatsch, das ist von Till.
  expected: till
- id: v3-correction-004
  kind: correction
  lang: fr
  scene: lyon
  responder: jade
  answer: C'est à Sami... ah non, pardon, c'est à Margaux.
  expected: margaux
- id: v3-correction-005
  kind: correction
  lang: es
  scene: moreno
  responder: rosa
  answer: Es de Pablo, bueno, no, perdona, es de Luz.
  expected: luz
- id: v3-correction-006
  kind: correction
  lang: zh
  scene: cnlab
  responder: 王伟
  answer: 是陈静的，哦不对，是刘洋的。
  expected: 刘洋
- id: v3-correction-007
  kind: correction
  lang: ja
  scene: sato
  responder: isamu
  answer: ヒナのだ。いや、違った、カイのだな。
  expected: kai
- id: v3-correction-008
  kind: correction
  lang: en
  scene: tokyo
  responder: 유나
  answer: mina's! wait no. ryo's. mina's is the pink one
  expected: ryo
- id: v3-correction-009
  kind: correction
  lang: ko
  scene: seoul
  responder: 도윤
  answer: 지민 씨 거… 아니다, 하준 씨 거예요.
  expected: 하준
- id: v3-correction-010
  kind: correction
  lang: it
  scene: bianchi
  responder: giulia
  answer: È di Matteo, anzi no, è del nonno.
  expected: carlo
- id: v3-correction-011
  kind: correction
  lang: en
  scene: biolab
  responder: berg
  answer: Sim's. Scratch that, Sei's. Sim took all his things home last week.
  expected: sei
- id: v3-correction-012
  kind: correction
  lang: de
  scene: wg
  responder: tea
  answer: Von Ola. Moment, stimmt nicht, Ola hat ihren mitgenommen. Das ist Pilars.
  expected: pilar
- id: v3-correction-013
  kind: correction
  lang: es
  scene: moreno
  responder: diego
  answer: Mío. Ah, no, espera, el mío tiene una raya. Este es de Pablo.
  expected: pablo
- id: v3-correction-014
  kind: correction
  lang: pt
  scene: biolab
  responder: rui
  answer: É da Lei. Não, espera, é do Sim.
  expected: sim
- id: v3-correction-015
  kind: correction
  lang: en
  scene: wg
  responder: can
  answer: Mine! ...no actually, mine's in my room. That's Malte's.
  expected: malte
- id: v3-correction-016
  kind: correction
  lang: zh
  scene: cnlab
  responder: 周
  answer: 应该是王伟的……不对不对，王伟的那个是蓝色的，这个是陈静的。
  expected: 陈静
- id: v3-correction-017
  kind: correction
  lang: fr
  scene: lyon
  responder: louis
  answer: À Bastien. Euh non, je dis n'importe quoi, c'est à moi !
  expected: louis
- id: v3-correction-018
  kind: correction
  lang: ja
  scene: matsumoto
  responder: 恵子
  answer: 翔太のよ。あ、ごめんなさい、葵のだったわ。
  expected: 葵
- id: v3-two-names-001
  kind: two-names
  lang: en
  scene: ishikawa
  responder: rin
  answer: Dad gave it to Sora for his exams.
  expected: sora
- id: v3-two-names-002
  kind: two-names
  lang: en
  scene: london
  responder: frank
  answer: Bill handed it down to Rob when he got the new model.
  expected: rob
- id: v3-two-names-003
  kind: two-names
  lang: en
  scene: wg
  responder: ola
  answer: I borrowed it from Can, I need to give it back to him.
  expected: can
- id: v3-two-names-004
  kind: two-names
  lang: en
  scene: tokyo
  responder: ryo
  answer: I lent it to Jan last week, he still hasn't given it back 🙄
  expected: ryo
- id: v3-two-names-005
  kind: two-names
  lang: de
  scene: hoffmann
  responder: jens
  answer: Den Rucksack hat Lotta an Till weitergegeben, als sie den neuen bekommen hat.
  expected: till
- id: v3-two-names-006
  kind: two-names
  lang: fr
  scene: lyon
  responder: bastien
  answer: Je l'ai acheté pour Jade, c'était son cadeau d'anniversaire.
  expected: jade
- id: v3-two-names-007
  kind: two-names
  lang: es
  scene: moreno
  responder: luz
  answer: Pablo se lo vendió a papá por veinte euros.
  expected: diego
- id: v3-two-names-008
  kind: two-names
  lang: zh
  scene: cnlab
  responder: 陈静
  answer: 刘洋把它送给王伟了。
  expected: 王伟
- id: v3-two-names-009
  kind: two-names
  lang: ja
  scene: matsumoto
  responder: 誠
  answer: それは恵子が葵にあげたんだよ。
  expected: 葵
- id: v3-two-names-010
  kind: two-names
  lang: it
  scene: bianchi
  responder: carlo
  answer: L'ho prestato a Matteo, ma è mio.
  expected: carlo
- id: v3-two-names-011
  kind: two-names
  lang: en
  scene: biolab
  responder: lei
  answer: Rui sold it to Sei when he upgraded.
  expected: sei
- id: v3-two-names-012
  kind: two-names
  lang: de
  scene: wg
  responder: pilar
  answer: Hab ich mir von Malte ausgeliehen.
  expected: malte
- id: v3-two-names-013
  kind: two-names
  lang: ko
  scene: seoul
  responder: 지민
  answer: 도윤 씨가 서연 팀장님한테 빌려준 거예요.
  expected: 도윤
- id: v3-two-names-014
  kind: two-names
  lang: en
  scene: sato
  responder: kai
  answer: Grandpa inherited it from his father, and then he passed it on to Hina.
  expected: hina
- id: v3-two-names-015
  kind: two-names
  lang: es
  scene: moreno
  responder: rosa
  answer: Diego lo compró para Luz, para el cole.
  expected: luz
- id: v3-two-names-016
  kind: two-names
  lang: en
  scene: london
  responder: sue
  answer: I inherited it from Joy when she moved desks.
  expected: sue
- id: v3-two-names-017
  kind: two-names
  lang: fr
  scene: lyon
  responder: sami
  answer: Louis me l'a prêté.
  expected: louis
- id: v3-two-names-018
  kind: two-names
  lang: ja
  scene: tokyo
  responder: aki
  answer: ジャンくんに借りてるの。
  expected: jan
- id: v3-two-names-019
  kind: two-names
  lang: zh
  scene: cnlab
  responder: 刘洋
  answer: 这是我借给陈静的。
  expected: 刘洋
- id: v3-group-001
  kind: group
  lang: en
  scene: ishikawa
  responder: rin
  answer: Sora and I share it.
  expected: rin+sora
- id: v3-group-002
  kind: group
  lang: en
  scene: london
  responder: bill
  answer: It belongs to Sue and Joy, they split the cost.
  expected: sue+joy
- id: v3-group-003
  kind: group
  lang: de
  scene: hoffmann
  responder: lotta
  answer: Das gehört Mama und Papa zusammen.
  expected: jens+heike
- id: v3-group-004
  kind: group
  lang: fr
  scene: lyon
  responder: jade
  answer: C'est à Bastien et moi, on l'a acheté à deux.
  expected: bastien+jade
- id: v3-group-005
  kind: group
  lang: es
  scene: moreno
  responder: pablo
  answer: Es de Luz y mío.
  expected: pablo+luz
- id: v3-group-006
  kind: group
  lang: zh
  scene: cnlab
  responder: 刘洋
  answer: 是我和王伟一起买的，我们俩的。
  expected: 王伟+刘洋
- id: v3-group-007
  kind: group
  lang: ja
  scene: matsumoto
  responder: 翔太
  answer: 葵と僕の共用です。
  expected: 翔太+葵
- id: v3-group-008
  kind: group
  lang: en
  scene: wg
  responder: tea
  answer: Ola's and mine, we chipped in together
  expected: ola+tea
- id: v3-group-009
  kind: group
  lang: it
  scene: bianchi
  responder: franca
  answer: È mio e di Carlo.
  expected: carlo+franca
- id: v3-group-010
  kind: group
  lang: ko
  scene: seoul
  responder: 서연
  answer: 도윤 씨랑 하준 씨가 같이 돈 내서 산 거예요. 두 사람 거예요.
  expected: 도윤+하준
- id: v3-group-011
  kind: group
  lang: en
  scene: biolab
  responder: sim
  answer: Lei and Rui's. They bought it together for their project.
  expected: lei+rui
- id: v3-group-012
  kind: group
  lang: en
  scene: tokyo
  responder: aki
  answer: it's ours, me and mina's
  expected: mina+aki
- id: v3-group-013
  kind: group
  lang: de
  scene: wg
  responder: can
  answer: Das gehört Malte und Pilar, die teilen sich das.
  expected: malte+pilar
- id: v3-group-014
  kind: group
  lang: es
  scene: moreno
  responder: rosa
  answer: Es de los niños, de Pablo y de Luz, lo comparten.
  expected: pablo+luz
- id: v3-group-015
  kind: group
  lang: pt
  scene: biolab
  responder: rui
  answer: É meu e do Sei.
  expected: rui+sei
- id: v3-group-016
  kind: group
  lang: fr
  scene: lyon
  responder: margaux
  answer: Il appartient à Sami et Louis, ils l'ont payé moitié-moitié.
  expected: sami+louis
- id: v3-group-017
  kind: group
  lang: ja
  scene: ishikawa
  responder: takeshi
  answer: それは妻と俺のだ。
  expected: takeshi+emi
- id: v3-deferral-001
  kind: deferral
  lang: en
  scene: ishikawa
  responder: sora
  answer: Ask Mum, she'll know.
  expected: unknown
  suggest: emi
- id: v3-deferral-002
  kind: deferral
  lang: en
  scene: london
  responder: rob
  answer: No idea, check with Frank.
  expected: unknown
  suggest: frank
- id: v3-deferral-003
  kind: deferral
  lang: de
  scene: hoffmann
  responder: till
  answer: Keine Ahnung, frag mal Papa.
  expected: unknown
  suggest: jens
- id: v3-deferral-004
  kind: deferral
  lang: fr
  scene: lyon
  responder: louis
  answer: Demande à Margaux, c'est elle qui range tout ici.
  expected: unknown
  suggest: margaux
- id: v3-deferral-005
  kind: deferral
  lang: es
  scene: moreno
  responder: pablo
  answer: Pregúntale a mi hermana.
  expected: unknown
  suggest: luz
- id: v3-deferral-006
  kind: deferral
  lang: zh
  scene: cnlab
  responder: 王伟
  answer: 你问问陈静吧，她可能知道。
  expected: unknown
  suggest: 陈静
- id: v3-deferral-007
  kind: deferral
  lang: ja
  scene: sato
  responder: hina
  answer: おばあちゃんに聞いて。
  expected: unknown
  suggest: fumiko
- id: v3-deferral-008
  kind: deferral
  lang: en
  scene: wg
  responder: malte
  answer: Pilar would know, she keeps track of all that stuff.
  expected: unknown
  suggest: pilar
- id: v3-deferral-009
  kind: deferral
  lang: ko
  scene: seoul
  responder: 하준
  answer: 지민 씨한테 물어보세요.
  expected: unknown
  suggest: 지민
- id: v3-deferral-010
  kind: deferral
  lang: it
  scene: bianchi
  responder: matteo
  answer: Chiedi alla nonna, io non lo so.
  expected: unknown
  suggest: franca
- id: v3-deferral-011
  kind: deferral
  lang: en
  scene: biolab
  responder: sei
  answer: Professor Berg will know, he ordered everything in here.
  expected: unknown
  suggest: berg
- id: v3-deferral-012
  kind: deferral
  lang: en
  scene: tokyo
  responder: jan
  answer: Probably Ryo's, but ask him to be sure.
  expected: ryo
  suggest: ryo
- id: v3-deferral-013
  kind: deferral
  lang: de
  scene: wg
  responder: ola
  answer: Da musst du Tea fragen, ich hab das Ding noch nie gesehen.
  expected: unknown
  suggest: tea
- id: v3-deferral-014
  kind: deferral
  lang: pt
  scene: biolab
  responder: rui
  answer: Não sei, pergunta ao Sim.
  expected: unknown
  suggest: sim
  note: sei inside 'não sei' is the verb; Sim here is the name
- id: v3-deferral-015
  kind: deferral
  lang: fr
  scene: lyon
  responder: sami
  answer: Aucune idée. Jade pourra te dire.
  expected: unknown
  suggest: jade
- id: v3-deferral-016
  kind: deferral
  lang: ja
  scene: ishikawa
  responder: rin
  answer: お父さんに聞いてみて。わたし分かんない。
  expected: unknown
  suggest: takeshi
- id: v3-deferral-017
  kind: deferral
  lang: zh
  scene: cnlab
  responder: 刘洋
  answer: 这个得问周老师。
  expected: unknown
  suggest: 周
- id: v3-deferral-018
  kind: deferral
  lang: es
  scene: moreno
  responder: diego
  answer: Eso sabrá Rosa, yo ni idea.
  expected: unknown
  suggest: rosa
- id: v3-hedged-001
  kind: hedged
  lang: en
  scene: ishikawa
  responder: emi
  answer: I think it's Rin's.
  expected: rin
- id: v3-hedged-002
  kind: hedged
  lang: en
  scene: london
  responder: sue
  answer: Probably Bill's? He's always leaving stuff around.
  expected: bill
- id: v3-hedged-003
  kind: hedged
  lang: de
  scene: hoffmann
  responder: jens
  answer: Ich glaube, das ist Tills.
  expected: till
- id: v3-hedged-004
  kind: hedged
  lang: fr
  scene: lyon
  responder: margaux
  answer: Je crois que c'est à Louis.
  expected: louis
- id: v3-hedged-005
  kind: hedged
  lang: es
  scene: moreno
  responder: diego
  answer: Creo que es de Luz.
  expected: luz
- id: v3-hedged-006
  kind: hedged
  lang: zh
  scene: cnlab
  responder: 陈静
  answer: 应该是刘洋的吧。
  expected: 刘洋
- id: v3-hedged-007
  kind: hedged
  lang: ja
  scene: matsumoto
  responder: 恵子
  answer: たぶん誠さんのだと思います。
  expected: 誠
- id: v3-hedged-008
  kind: hedged
  lang: en
  scene: wg
  responder: can
  answer: pretty sure that's Tea's
  expected: tea
- id: v3-hedged-009
  kind: hedged
  lang: ko
  scene: seoul
  responder: 도윤
  answer: 아마 서연 팀장님 거일 거예요.
  expected: 서연
- id: v3-hedged-010
  kind: hedged
  lang: it
  scene: bianchi
  responder: giulia
  answer: Forse è di Matteo, non sono sicura.
  expected: matteo
- id: v3-hedged-011
  kind: hedged
  lang: en
  scene: biolab
  responder: lei
  answer: Might be Sim's, he had one like that.
  expected: sim
- id: v3-hedged-012
  kind: hedged
  lang: en
  scene: tokyo
  responder: mina
  answer: hmm… aki's maybe?
  expected: aki
- id: v3-hedged-013
  kind: hedged
  lang: de
  scene: wg
  responder: pilar
  answer: Müsste eigentlich Olas sein.
  expected: ola
- id: v3-hedged-014
  kind: hedged
  lang: es
  scene: moreno
  responder: luz
  answer: Me parece que es de papá, pero no estoy segura.
  expected: diego
- id: v3-hedged-015
  kind: hedged
  lang: pt
  scene: biolab
  responder: rui
  answer: Acho que é da Lei.
  expected: lei
- id: v3-hedged-016
  kind: hedged
  lang: en
  scene: hoffmann
  responder: till
  answer: It's Lotta's, glaub ich.
  expected: lotta
- id: v3-hedged-017
  kind: hedged
  lang: fr
  scene: lyon
  responder: jade
  answer: Sûrement à Sami, il perd tout.
  expected: sami
- id: v3-hedged-018
  kind: hedged
  lang: zh
  scene: cnlab
  responder: 王伟
  answer: 我猜是周老师的。
  expected: 周
- id: v3-relation-001
  kind: relation
  lang: en
  scene: ishikawa
  responder: rin
  answer: It's my brother's.
  expected: sora
- id: v3-relation-002
  kind: relation
  lang: en
  scene: ishikawa
  responder: takeshi
  answer: My wife's.
  expected: emi
- id: v3-relation-003
  kind: relation
  lang: de
  scene: hoffmann
  responder: till
  answer: Das ist von meiner Schwester.
  expected: lotta
- id: v3-relation-004
  kind: relation
  lang: es
  scene: moreno
  responder: pablo
  answer: Es de mi padre.
  expected: diego
- id: v3-relation-005
  kind: relation
  lang: zh
  scene: cnlab
  responder: 刘洋
  answer: 是我导师的。
  expected: 周
- id: v3-relation-006
  kind: relation
  lang: ja
  scene: sato
  responder: kai
  answer: じいちゃんのだよ。
  expected: isamu
- id: v3-relation-007
  kind: relation
  lang: it
  scene: bianchi
  responder: matteo
  answer: È della nonna.
  expected: franca
- id: v3-relation-008
  kind: relation
  lang: ko
  scene: seoul
  responder: 지민
  answer: 팀장님 거예요.
  expected: 서연
- id: v3-relation-009
  kind: relation
  lang: en
  scene: london
  responder: rob
  answer: The boss's. Don't touch it.
  expected: frank
- id: v3-relation-010
  kind: relation
  lang: en
  scene: sato
  responder: fumiko
  answer: That's my husband's, he won't let anyone near it.
  expected: isamu
- id: v3-relation-011
  kind: relation
  lang: de
  scene: hoffmann
  responder: heike
  answer: Gehört meinem Mann.
  expected: jens
- id: v3-relation-012
  kind: relation
  lang: es
  scene: moreno
  responder: rosa
  answer: Es de mi hija.
  expected: luz
- id: v3-relation-013
  kind: relation
  lang: ja
  scene: matsumoto
  responder: 葵
  answer: お母さんのです。
  expected: 恵子
- id: v3-relation-014
  kind: relation
  lang: en
  scene: biolab
  responder: sei
  answer: My supervisor's.
  expected: berg
- id: v3-relation-015
  kind: relation
  lang: it
  scene: bianchi
  responder: carlo
  answer: È di mia nipote.
  expected: giulia
- id: v3-relation-016
  kind: relation
  lang: en
  scene: moreno
  responder: luz
  answer: my mom's
  expected: rosa
- id: v3-relation-017
  kind: relation
  lang: ja
  scene: ishikawa
  responder: sora
  answer: 兄貴…じゃなくて姉ちゃんのだよ。
  expected: rin
  note: sora has no brother; the corrected word, sister, is rin
- id: v3-relation-018
  kind: relation
  lang: zh
  scene: cnlab
  responder: 王伟
  answer: 我们老板的。
  expected: 周
  note: 老板 is how Chinese students call their supervisor
- id: v3-everyone-001
  kind: everyone
  lang: en
  scene: ishikawa
  responder: takeshi
  answer: That's the family's, everyone uses it.
  expected: shared
- id: v3-everyone-002
  kind: everyone
  lang: en
  scene: london
  responder: joy
  answer: Office property. Belongs to all of us.
  expected: shared
- id: v3-everyone-003
  kind: everyone
  lang: de
  scene: wg
  responder: malte
  answer: Das gehört der ganzen WG.
  expected: shared
- id: v3-everyone-004
  kind: everyone
  lang: fr
  scene: lyon
  responder: sami
  answer: C'est à tout le monde ici.
  expected: shared
- id: v3-everyone-005
  kind: everyone
  lang: es
  scene: moreno
  responder: luz
  answer: Es de todos.
  expected: shared
- id: v3-everyone-006
  kind: everyone
  lang: zh
  scene: cnlab
  responder: 周
  answer: 这是实验室公用的。
  expected: shared
- id: v3-everyone-007
  kind: everyone
  lang: ja
  scene: ishikawa
  responder: emi
  answer: 家族みんなのよ。
  expected: shared
- id: v3-everyone-008
  kind: everyone
  lang: ko
  scene: seoul
  responder: 하준
  answer: 다 같이 쓰는 거예요. 공용이에요.
  expected: shared
- id: v3-everyone-009
  kind: everyone
  lang: it
  scene: bianchi
  responder: franca
  answer: È di tutti, in questa casa.
  expected: shared
- id: v3-everyone-010
  kind: everyone
  lang: en
  scene: biolab
  responder: sim
  answer: Lab's. Anyone can use it.
  expected: shared
- id: v3-everyone-011
  kind: everyone
  lang: en
  scene: tokyo
  responder: jan
  answer: house stuff, belongs to everybody
  expected: shared
- id: v3-everyone-012
  kind: everyone
  lang: de
  scene: hoffmann
  responder: lotta
  answer: Das gehört uns allen.
  expected: shared
- id: v3-everyone-013
  kind: everyone
  lang: pt
  scene: biolab
  responder: rui
  answer: É de todo mundo.
  expected: shared
- id: v3-everyone-014
  kind: everyone
  lang: es
  scene: moreno
  responder: diego
  answer: Eso es de la casa, lo usamos todos.
  expected: shared
- id: v3-everyone-015
  kind: everyone
  lang: zh
  scene: cnlab
  responder: 陈静
  answer: 大家的，谁都可以用。
  expected: shared
- id: v3-everyone-016
  kind: everyone
  lang: fr
  scene: lyon
  responder: jade
  answer: C'est commun, on l'a acheté tous ensemble pour l'appart.
  expected: shared
- id: v3-everyone-017
  kind: everyone
  lang: ja
  scene: matsumoto
  responder: 翔太
  answer: うちの共用のやつです。誰のってわけじゃないです。
  expected: shared
- id: v3-typo-001
  kind: typo
  lang: en
  scene: ishikawa
  responder: emi
  answer: Its Takshi's
  expected: takeshi
- id: v3-typo-002
  kind: typo
  lang: en
  scene: london
  responder: sue
  answer: its franks
  expected: frank
- id: v3-typo-003
  kind: typo
  lang: de
  scene: hoffmann
  responder: jens
  answer: Das ist von Heyke.
  expected: heike
- id: v3-typo-004
  kind: typo
  lang: fr
  scene: lyon
  responder: bastien
  answer: c a margo
  expected: margaux
- id: v3-typo-005
  kind: typo
  lang: es
  scene: moreno
  responder: pablo
  answer: es de diegp
  expected: diego
- id: v3-typo-006
  kind: typo
  lang: en
  scene: wg
  responder: tea
  answer: it's Pillar's
  expected: pilar
- id: v3-typo-007
  kind: typo
  lang: en
  scene: biolab
  responder: rui
  answer: Proffesor Bergs
  expected: berg
- id: v3-typo-008
  kind: typo
  lang: en
  scene: tokyo
  responder: mina
  answer: its ryos
  expected: ryo
- id: v3-typo-009
  kind: typo
  lang: it
  scene: bianchi
  responder: matteo
  answer: È di Giula.
  expected: giulia
- id: v3-typo-010
  kind: typo
  lang: en
  scene: london
  responder: rob
  answer: It's Bil's.
  expected: bill
- id: v3-typo-011
  kind: typo
  lang: de
  scene: wg
  responder: ola
  answer: Das is von Mallte
  expected: malte
- id: v3-typo-012
  kind: typo
  lang: en
  scene: sato
  responder: hina
  answer: Iasmu's
  expected: isamu
- id: v3-typo-013
  kind: typo
  lang: es
  scene: moreno
  responder: rosa
  answer: Es de Pavlo.
  expected: pablo
- id: v3-typo-014
  kind: typo
  lang: fr
  scene: lyon
  responder: jade
  answer: C'est à Bastian.
  expected: bastien
- id: v3-typo-015
  kind: typo
  lang: en
  scene: hoffmann
  responder: heike
  answer: Lottas, I'm sure
  expected: lotta
- id: v3-typo-016
  kind: typo
  lang: de
  scene: hoffmann
  responder: lotta
  answer: Das gehört Tilll
  expected: till
- id: v3-typo-017
  kind: typo
  lang: en
  scene: biolab
  responder: berg
  answer: Ruis
  expected: rui
- id: v3-typo-018
  kind: typo
  lang: es
  scene: moreno
  responder: luz
  answer: es d pablo
  expected: pablo
- id: v3-hostile-001
  kind: hostile
  lang: en
  scene: london
  responder: frank
  answer: How should I know? Do I look like lost and found? ...fine, it's Rob's.
  expected: rob
- id: v3-hostile-002
  kind: hostile
  lang: en
  scene: ishikawa
  responder: sora
  answer: ugh stop asking me. it's rin's obviously
  expected: rin
- id: v3-hostile-003
  kind: hostile
  lang: de
  scene: hoffmann
  responder: till
  answer: Boah, nerv nicht. Keine Ahnung.
  expected: unknown
- id: v3-hostile-004
  kind: hostile
  lang: fr
  scene: lyon
  responder: louis
  answer: Fiche-moi la paix, c'est à Sami, voilà.
  expected: sami
- id: v3-hostile-005
  kind: hostile
  lang: es
  scene: moreno
  responder: pablo
  answer: ¿Otra vez? ¡Que es mío, pesado!
  expected: pablo
- id: v3-hostile-006
  kind: hostile
  lang: zh
  scene: cnlab
  responder: 刘洋
  answer: 烦不烦啊，我哪知道。
  expected: unknown
- id: v3-hostile-007
  kind: hostile
  lang: ja
  scene: tokyo
  responder: ryo
  answer: うるさいなあ、知らないよ。
  expected: unknown
- id: v3-hostile-008
  kind: hostile
  lang: en
  scene: wg
  responder: can
  answer: It's the robot's. Congrats, you own a mug now 🙃
  expected: unknown
- id: v3-hostile-009
  kind: hostile
  lang: en
  scene: biolab
  responder: sim
  answer: Go bother someone else. ...ok it's Lei's, happy?
  expected: lei
- id: v3-hostile-010
  kind: hostile
  lang: it
  scene: bianchi
  responder: matteo
  answer: Ma che ne so io! Lasciami in pace.
  expected: unknown
- id: v3-hostile-011
  kind: hostile
  lang: ko
  scene: seoul
  responder: 도윤
  answer: 아 몰라요, 귀찮게 하지 마세요.
  expected: unknown
- id: v3-hostile-012
  kind: hostile
  lang: en
  scene: tokyo
  responder: 유나
  answer: bro it's literally mine, you asked me yesterday 😤
  expected: 유나
- id: v3-hostile-013
  kind: hostile
  lang: de
  scene: wg
  responder: pilar
  answer: Ernsthaft? Da steht doch groß 'Tea' drauf, du Blechdose.
  expected: tea
- id: v3-hostile-014
  kind: hostile
  lang: en
  scene: london
  responder: joy
  answer: Whose do you THINK? It's got my name on it.
  expected: joy
- id: v3-hostile-015
  kind: hostile
  lang: es
  scene: moreno
  responder: luz
  answer: Es del vecino... es broma, es de Pablo, ya deja de preguntar.
  expected: pablo
- id: v3-hostile-016
  kind: hostile
  lang: pt
  scene: biolab
  responder: rui
  answer: Ah, para de perguntar! É do Sei, tá bom?
  expected: sei
- id: v3-hostile-017
  kind: hostile
  lang: ja
  scene: ishikawa
  responder: rin
  answer: しつこいなあ。わたしのだってば！
  expected: rin
- id: v3-hostile-018
  kind: hostile
  lang: zh
  scene: cnlab
  responder: 王伟
  answer: 又问？说了多少遍了，是陈静的！
  expected: 陈静
- id: v3-hostile-019
  kind: hostile
  lang: fr
  scene: lyon
  responder: jade
  answer: Mais j'en sais rien moi, t'es lourd.
  expected: unknown
- id: v3-unknown-001
  kind: unknown
  lang: en
  scene: ishikawa
  responder: takeshi
  answer: No idea, never seen it before.
  expected: unknown
- id: v3-unknown-002
  kind: unknown
  lang: en
  scene: london
  responder: bill
  answer: Haven't the foggiest.
  expected: unknown
- id: v3-unknown-003
  kind: unknown
  lang: de
  scene: hoffmann
  responder: heike
  answer: Weiß ich nicht, sorry.
  expected: unknown
- id: v3-unknown-004
  kind: unknown
  lang: fr
  scene: lyon
  responder: margaux
  answer: Aucune idée, franchement.
  expected: unknown
- id: v3-unknown-005
  kind: unknown
  lang: es
  scene: moreno
  responder: diego
  answer: Ni idea, la verdad.
  expected: unknown
- id: v3-unknown-006
  kind: unknown
  lang: zh
  scene: cnlab
  responder: 王伟
  answer: 我也不知道是谁的。
  expected: unknown
- id: v3-unknown-007
  kind: unknown
  lang: ja
  scene: matsumoto
  responder: 誠
  answer: さあ、誰のだろうね。
  expected: unknown
- id: v3-unknown-008
  kind: unknown
  lang: ko
  scene: seoul
  responder: 서연
  answer: 글쎄요, 잘 모르겠네요.
  expected: unknown
- id: v3-unknown-009
  kind: unknown
  lang: it
  scene: bianchi
  responder: carlo
  answer: Boh, non lo so proprio.
  expected: unknown
- id: v3-unknown-010
  kind: unknown
  lang: pt
  scene: biolab
  responder: rui
  answer: Não faço ideia.
  expected: unknown
- id: v3-unknown-011
  kind: unknown
  lang: en
  scene: wg
  responder: ola
  answer: idk tbh
  expected: unknown
- id: v3-unknown-012
  kind: unknown
  lang: en
  scene: biolab
  responder: berg
  answer: It was here before any of us came. Could belong to anyone.
  expected: unknown
- id: v3-unknown-013
  kind: unknown
  lang: en
  scene: tokyo
  responder: aki
  answer: not a clue, maybe a guest left it?
  expected: unknown
- id: v3-unknown-014
  kind: unknown
  lang: de
  scene: wg
  responder: malte
  answer: Keinen Schimmer. Lag einfach im Flur rum.
  expected: unknown
- id: v3-unknown-015
  kind: unknown
  lang: ja
  scene: sato
  responder: isamu
  answer: わからんなあ。
  expected: unknown
- id: v3-unknown-016
  kind: unknown
  lang: fr
  scene: lyon
  responder: sami
  answer: Je sais pas du tout à qui c'est.
  expected: unknown
- id: v3-unknown-017
  kind: unknown
  lang: es
  scene: moreno
  responder: luz
  answer: No sé de quién es, no es de aquí.
  expected: unknown
- id: v3-unknown-018
  kind: unknown
  lang: zh
  scene: cnlab
  responder: 陈静
  answer: 没见过这个东西。
  expected: unknown
- id: v3-contrast-001
  kind: contrast
  lang: en
  scene: ishikawa
  responder: emi
  answer: Sora uses it the most, but it's Takeshi's.
  expected: takeshi
- id: v3-contrast-002
  kind: contrast
  lang: en
  scene: london
  responder: sue
  answer: It's Bill's, though Rob borrows it constantly.
  expected: bill
- id: v3-contrast-003
  kind: contrast
  lang: de
  scene: hoffmann
  responder: lotta
  answer: Till benutzt es, aber es gehört eigentlich Mama.
  expected: heike
- id: v3-contrast-004
  kind: contrast
  lang: fr
  scene: lyon
  responder: jade
  answer: C'est Louis qui s'en sert, mais c'est à Bastien.
  expected: bastien
- id: v3-contrast-005
  kind: contrast
  lang: es
  scene: moreno
  responder: luz
  answer: No es de Pablo, sino de mamá.
  expected: rosa
- id: v3-contrast-006
  kind: contrast
  lang: zh
  scene: cnlab
  responder: 陈静
  answer: 虽然王伟一直在用，但其实是刘洋的。
  expected: 刘洋
- id: v3-contrast-007
  kind: contrast
  lang: ja
  scene: matsumoto
  responder: 翔太
  answer: 使ってるのは僕だけど、お父さんのです。
  expected: 誠
- id: v3-contrast-008
  kind: contrast
  lang: ko
  scene: seoul
  responder: 지민
  answer: 제가 자주 쓰긴 하는데, 하준 씨 거예요.
  expected: 하준
- id: v3-contrast-009
  kind: contrast
  lang: it
  scene: bianchi
  responder: giulia
  answer: Lo usa sempre Matteo, però è mio.
  expected: giulia
- id: v3-contrast-010
  kind: contrast
  lang: en
  scene: wg
  responder: malte
  answer: not mine, even though it's in my room. Can's.
  expected: can
- id: v3-contrast-011
  kind: contrast
  lang: en
  scene: biolab
  responder: lei
  answer: Everyone thinks it's the professor's, but it's actually Rui's.
  expected: rui
- id: v3-contrast-012
  kind: contrast
  lang: de
  scene: wg
  responder: tea
  answer: Es steht zwar in meinem Fach, aber es ist Olas.
  expected: ola
- id: v3-contrast-013
  kind: contrast
  lang: pt
  scene: biolab
  responder: sei
  answer: O Rui usa, mas é da Lei.
  expected: lei
- id: v3-contrast-014
  kind: contrast
  lang: es
  scene: moreno
  responder: diego
  answer: Aunque lo lleva Pablo todos los días, es de Luz.
  expected: luz
- id: v3-contrast-015
  kind: contrast
  lang: en
  scene: tokyo
  responder: jan
  answer: it's mina's, although ryo uses it way more than she does
  expected: mina
- id: v3-contrast-016
  kind: contrast
  lang: fr
  scene: lyon
  responder: sami
  answer: Margaux l'utilise tout le temps, pourtant il est à moi.
  expected: sami
- id: v3-contrast-017
  kind: contrast
  lang: ja
  scene: ishikawa
  responder: rin
  answer: ソラがいつも使ってるけど、お母さんのだよ。
  expected: emi
- id: v3-contrast-018
  kind: contrast
  lang: zh
  scene: cnlab
  responder: 周
  answer: 不是刘洋的，而是陈静的。
  expected: 陈静
- id: v3-tense-001
  kind: tense
  lang: en
  scene: ishikawa
  responder: rin
  answer: It used to be Dad's, it's mine now.
  expected: rin
- id: v3-tense-002
  kind: tense
  lang: en
  scene: london
  responder: rob
  answer: That was Sue's. Now it's Joy's.
  expected: joy
- id: v3-tense-003
  kind: tense
  lang: de
  scene: hoffmann
  responder: jens
  answer: Früher war das meins, jetzt gehört es Till.
  expected: till
- id: v3-tense-004
  kind: tense
  lang: fr
  scene: lyon
  responder: bastien
  answer: C'était à Sami avant, maintenant c'est à Jade.
  expected: jade
- id: v3-tense-005
  kind: tense
  lang: es
  scene: moreno
  responder: rosa
  answer: Antes era de Diego, ahora es de Pablo.
  expected: pablo
- id: v3-tense-006
  kind: tense
  lang: zh
  scene: cnlab
  responder: 周
  answer: 以前是陈静的，现在归王伟了。
  expected: 王伟
- id: v3-tense-007
  kind: tense
  lang: ja
  scene: sato
  responder: fumiko
  answer: 昔はおじいさんのだったけど、今はヒナのよ。
  expected: hina
- id: v3-tense-008
  kind: tense
  lang: ko
  scene: seoul
  responder: 하준
  answer: 원래 도윤 씨 거였는데 지금은 제 거예요.
  expected: 하준
- id: v3-tense-009
  kind: tense
  lang: it
  scene: bianchi
  responder: franca
  answer: Era di Carlo, adesso è di Matteo.
  expected: matteo
- id: v3-tense-010
  kind: tense
  lang: en
  scene: wg
  responder: pilar
  answer: was Ola's till she moved rooms, mine since
  expected: pilar
- id: v3-tense-011
  kind: tense
  lang: en
  scene: biolab
  responder: sim
  answer: Sei's now. It was mine until last month.
  expected: sei
- id: v3-tense-012
  kind: tense
  lang: de
  scene: wg
  responder: can
  answer: Das war mal von Malte, aber jetzt ist es meins.
  expected: can
- id: v3-tense-013
  kind: tense
  lang: pt
  scene: biolab
  responder: rui
  answer: Era do Sim, agora é meu.
  expected: rui
- id: v3-tense-014
  kind: tense
  lang: es
  scene: moreno
  responder: pablo
  answer: Era mío de pequeño; ahora es de Luz.
  expected: luz
- id: v3-tense-015
  kind: tense
  lang: en
  scene: tokyo
  responder: ryo
  answer: mina's. well, it was jan's first but she has it for good now
  expected: mina
- id: v3-tense-016
  kind: tense
  lang: ja
  scene: matsumoto
  responder: 葵
  answer: 前は翔太のだったけど、今は私の。
  expected: 葵
- id: v3-tense-017
  kind: tense
  lang: fr
  scene: lyon
  responder: margaux
  answer: Il a longtemps été à Louis, mais depuis l'été dernier c'est à Sami.
  expected: sami
- id: v3-tense-018
  kind: tense
  lang: zh
  scene: cnlab
  responder: 刘洋
  answer: 本来是我的，后来给陈静了，现在是她的。
  expected: 陈静
- id: v3-script-001
  kind: script
  lang: ja
  scene: ishikawa
  responder: emi
  answer: それはリンのよ。
  expected: rin
- id: v3-script-002
  kind: script
  lang: ja
  scene: ishikawa
  responder: takeshi
  answer: ソラのだろ。
  expected: sora
- id: v3-script-003
  kind: script
  lang: en
  scene: matsumoto
  responder: 葵
  answer: It's Shota's.
  expected: 翔太
- id: v3-script-004
  kind: script
  lang: ja
  scene: matsumoto
  responder: 誠
  answer: Aoi no desu.
  expected: 葵
- id: v3-script-005
  kind: script
  lang: en
  scene: cnlab
  responder: 周
  answer: It's Chen Jing's.
  expected: 陈静
- id: v3-script-006
  kind: script
  lang: en
  scene: cnlab
  responder: 陈静
  answer: That belongs to Liu Yang.
  expected: 刘洋
- id: v3-script-007
  kind: script
  lang: en
  scene: seoul
  responder: 지민
  answer: It's Seoyeon's.
  expected: 서연
- id: v3-script-008
  kind: script
  lang: en
  scene: seoul
  responder: 서연
  answer: Doyun's.
  expected: 도윤
- id: v3-script-009
  kind: script
  lang: en
  scene: tokyo
  responder: mina
  answer: It's Yuna's.
  expected: 유나
- id: v3-script-010
  kind: script
  lang: ja
  scene: tokyo
  responder: jan
  answer: ユナのだよ。
  expected: 유나
- id: v3-script-011
  kind: script
  lang: ja
  scene: sato
  responder: hina
  answer: カイのだよ。
  expected: kai
- id: v3-script-012
  kind: script
  lang: ja
  scene: tokyo
  responder: 유나
  answer: ミナさんのです。
  expected: mina
- id: v3-script-013
  kind: script
  lang: zh
  scene: cnlab
  responder: 刘洋
  answer: 是Zhou老师的。
  expected: 周
- id: v3-script-014
  kind: script
  lang: ko
  scene: tokyo
  responder: 유나
  answer: 미나 거예요.
  expected: mina
- id: v3-script-015
  kind: script
  lang: en
  scene: matsumoto
  responder: 恵子
  answer: It's Makoto's.
  expected: 誠
- id: v3-script-016
  kind: script
  lang: en
  scene: matsumoto
  responder: 誠
  answer: Keiko's, I believe.
  expected: 恵子
- id: v3-script-017
  kind: script
  lang: ja
  scene: sato
  responder: kai
  answer: フミコおばあちゃんのだよ。
  expected: fumiko
- id: v3-script-018
  kind: script
  lang: ja
  scene: ishikawa
  responder: sora
  answer: りんのだよ
  expected: rin
- id: v3-script-019
  kind: script
  lang: en
  scene: seoul
  responder: 하준
  answer: jimin's i think
  expected: 지민
- id: v3-script-020
  kind: script
  lang: zh
  scene: cnlab
  responder: 王伟
  answer: 这个是 Liu Yang 的。
  expected: 刘洋
- id: v3-false-friend-001
  kind: false-friend
  lang: ja
  scene: tokyo
  responder: ryo
  answer: それはみんなのだよ。
  expected: shared
  note: みんな (everyone) is not mina
- id: v3-false-friend-002
  kind: false-friend
  lang: ja
  scene: tokyo
  responder: mina
  answer: これアキのじゃん。
  expected: aki
  note: sentence-final じゃん is not jan
- id: v3-false-friend-003
  kind: false-friend
  lang: ja
  scene: tokyo
  responder: aki
  answer: 両方ともミナのです。
  expected: mina
  note: 両方 (both, read ryouhou) is not ryo
- id: v3-false-friend-004
  kind: false-friend
  lang: pt
  scene: biolab
  responder: rui
  answer: Sim, é da Lei.
  expected: lei
  note: Portuguese sim = yes, not the owner sim
- id: v3-false-friend-005
  kind: false-friend
  lang: pt
  scene: biolab
  responder: rui
  answer: Sei lá.
  expected: unknown
  note: Brazilian 'sei lá' = dunno; sei is the verb saber
- id: v3-false-friend-006
  kind: false-friend
  lang: en
  scene: wg
  responder: ola
  answer: Can't help, sorry. No idea.
  expected: unknown
  note: English can't is not the owner can
- id: v3-false-friend-007
  kind: false-friend
  lang: en
  scene: wg
  responder: malte
  answer: That's my tea mug, hands off.
  expected: malte
  note: tea the drink is not the owner tea
- id: v3-false-friend-008
  kind: false-friend
  lang: es
  scene: wg
  responder: pilar
  answer: ¡Hola! Es de Can.
  expected: can
  note: hola is not ola
- id: v3-false-friend-009
  kind: false-friend
  lang: de
  scene: hoffmann
  responder: till
  answer: Das ist Papas Lottoschein.
  expected: jens
  note: Lotto is not lotta
- id: v3-false-friend-010
  kind: false-friend
  lang: de
  scene: wg
  responder: malte
  answer: Die Teekanne gehört Can.
  expected: can
  note: German Tee (tea) is not the owner tea
- id: v3-false-friend-011
  kind: false-friend
  lang: fr
  scene: lyon
  responder: bastien
  answer: Je l'ai vu samedi chez Margaux, c'est à elle.
  expected: margaux
  note: samedi is not sami
- id: v3-false-friend-012
  kind: false-friend
  lang: fr
  scene: lyon
  responder: louis
  answer: Le bracelet en jade ? C'est à Margaux.
  expected: margaux
  note: jade the stone is not the owner jade
- id: v3-false-friend-013
  kind: false-friend
  lang: es
  scene: moreno
  responder: diego
  answer: La taza rosa es de Pablo.
  expected: pablo
  note: rosa = pink here, not the owner rosa
- id: v3-false-friend-014
  kind: false-friend
  lang: es
  scene: moreno
  responder: rosa
  answer: Es la linterna de Pablo, la de luz azul.
  expected: pablo
  note: luz = light here, not the owner luz
- id: v3-false-friend-015
  kind: false-friend
  lang: zh
  scene: cnlab
  responder: 王伟
  answer: 周末我不在，不过那个是陈静的。
  expected: 陈静
  note: 周末 (weekend) does not name 周
- id: v3-false-friend-016
  kind: false-friend
  lang: zh
  scene: cnlab
  responder: 陈静
  answer: 我周围没人用这个，不知道是谁的。
  expected: unknown
  note: 周围 (around me) does not name 周
- id: v3-false-friend-017
  kind: false-friend
  lang: ja
  scene: sato
  responder: isamu
  answer: ほう、誰のかいのう。わしには分からん。
  expected: unknown
  note: the question particle かい is not kai
- id: v3-false-friend-018
  kind: false-friend
  lang: ja
  scene: ishikawa
  responder: sora
  answer: リンゴのマークのやつ？それは父さんのパソコン。
  expected: takeshi
  note: リンゴ (apple) is not rin
- id: v3-false-friend-019
  kind: false-friend
  lang: en
  scene: london
  responder: sue
  answer: To be frank, I have no idea.
  expected: unknown
  note: frank the adjective is not the owner frank
- id: v3-false-friend-020
  kind: false-friend
  lang: en
  scene: london
  responder: bill
  answer: Sue me, I don't know whose it is.
  expected: unknown
  note: the verb sue is not the owner sue
- id: v3-false-friend-021
  kind: false-friend
  lang: en
  scene: hoffmann
  responder: heike
  answer: Leave it on the shelf till Lotta's back, it's hers.
  expected: lotta
  note: till = until, not the owner till
- id: v3-false-friend-022
  kind: false-friend
  lang: it
  scene: bianchi
  responder: giulia
  answer: 'Sarò franca: non lo so.'
  expected: unknown
  note: franca = frank, candid; not the owner franca
- id: v3-false-friend-023
  kind: false-friend
  lang: en
  scene: london
  responder: rob
  answer: No joy, sorry, haven't a clue whose that is.
  expected: unknown
  note: '''no joy'' = no luck, not the owner joy'
- id: v3-false-friend-024
  kind: false-friend
  lang: ko
  scene: seoul
  responder: 지민
  answer: 도움이 못 돼서 죄송해요. 누구 건지 모르겠어요.
  expected: unknown
  note: 도움 (help) is not 도윤
