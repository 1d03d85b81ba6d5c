"""Possessives and answer phrases of the languages people in homes commonly answer in.

:func:`to_english` rewrites the phrases of German, French, Spanish, Italian, Portuguese,
Chinese and Korean (and the Japanese ones the English reader lacks) that say whose something
is into the English the rules read: first-person possessives ("das ist meins", "es mío",
"c'est à moi", "是我的", "제 거") into "mine", "es de Leo" / "c'est à Inès" / "das gehört Ben" /
"是Ken的" / "Lena 거" into "Leo's", relation words after "my" ("meiner Schwester", "mi padre",
"ma fille", "我妈妈") into English relation words, and the words for everyone, "I don't know",
"I think", "not", "ask", "used to be", "now", "but", "although" and the hand-over verbs.

Words of these languages that look like an owner's name are rewritten before any name is
looked for, so a foreign word is never fuzzy-matched to an owner: "meins" is "mine", not Mei;
"mía"/"mio" after a copula are "mine", not Mia or Mio; "gafas de sol" are sunglasses, not Sol's;
"mais" is "but", not Mai; "não" is "not", not Nao; "bene", "lì", "嘛" are not Ben, Li, Ma.

The table is ordered: longer, more specific phrases first. Matching ignores case except where a
name and a word differ only by case ("Es mía" is mine, "Es de Mia" is Mia's).
"""

from __future__ import annotations

import re

_W = r"([^\W\d_][\w'\-]*)"  # a word: a name or a relation word
_I = re.IGNORECASE
#: A name inside Chinese, Japanese or Korean text: a Latin word or a short run of CJK letters.
_CJK_W = r"([A-Za-z][A-Za-z\-]*|[\u3040-\u30ff\u4e00-\u9fff\uac00-\ud7a3]{1,4}?)"

#: Relation words of other languages and their English form (after a first-person possessive).
RELATION_WORDS: dict[str, str] = {
    # German
    "vater": "father", "papa": "dad", "papi": "dad", "mutter": "mother", "mama": "mum",
    "mami": "mum", "bruder": "brother", "schwester": "sister", "sohn": "son",
    "tochter": "daughter", "mann": "husband", "frau": "wife", "chef": "boss",
    "betreuer": "supervisor", "doktorvater": "supervisor",
    # French
    "père": "father", "mère": "mother", "frère": "brother", "sœur": "sister", "soeur": "sister",
    "fils": "son", "fille": "daughter", "mari": "husband", "femme": "wife", "maman": "mum",
    "directeur": "supervisor", "directrice": "supervisor",
    # Spanish / Italian / Portuguese
    "padre": "father", "papá": "dad", "madre": "mother", "mamá": "mum", "hermano": "brother",
    "hermana": "sister", "hijo": "son", "hija": "daughter", "marido": "husband",
    "esposo": "husband", "esposa": "wife", "mujer": "wife", "fratello": "brother",
    "sorella": "sister", "figlio": "son", "figlia": "daughter", "moglie": "wife",
    "pai": "father", "mãe": "mother", "irmão": "brother", "irmã": "sister",
    "filho": "son", "filha": "daughter", "profe": "professor", "profesor": "professor",
    "profesora": "professor", "professore": "professor", "professeur": "professor",
}  # fmt: skip
_REL_ALT = "|".join(sorted((re.escape(w) for w in RELATION_WORDS), key=len, reverse=True))

#: Chinese and Korean relation words (no possessive needed before them: "妈妈的", "누나 거").
_CJK_RELATIONS: dict[str, str] = {
    "爸爸": "father", "父亲": "father", "老爸": "father", "妈妈": "mother", "母亲": "mother",
    "老妈": "mother", "哥哥": "brother", "弟弟": "brother", "姐姐": "sister", "妹妹": "sister",
    "儿子": "son", "女儿": "daughter", "老公": "husband", "丈夫": "husband", "老婆": "wife",
    "妻子": "wife", "老师": "professor", "导师": "supervisor", "教授": "professor",
    "아빠": "father", "아버지": "father", "엄마": "mother", "어머니": "mother",
    "누나": "sister", "언니": "sister", "여동생": "sister", "형": "brother", "오빠": "brother",
    "남동생": "brother", "남편": "husband", "아내": "wife", "교수님": "professor",
    "선생님": "professor",
}  # fmt: skip
_CJK_REL_ALT = "|".join(sorted(_CJK_RELATIONS, key=len, reverse=True))

_MINE_WORDS = r"(?:mío|mía|míos|mías|mio|mia|miei|mie|meu|minha|meus|minhas)"
_COPULA = r"(?:es|son|era|fue|sea|è|e|é|era|sono|lo|la|el|il|la|é\s+o|é\s+a|o|a|ser|y|ed)"

# (pattern, replacement, flags) in order.
_TABLE: list[tuple[str, str, int]] = [
    # --- ours, everyone, third persons --------------------------------------------------
    (r"\bà\s+nous\s+(?:tous|toutes)\b|\b(?:de\s+)?todos\s+nosotr[oa]s\b|\buns\s+allen\b", " everyone's ", _I),
    (r"\bà\s+nous\b|\b(?:es|son)\s+nuestr[oa]s?\b|\bunsere?s?\b(?=\s*[.!,;]|\s*$)|\b(?:è|é)\s+(?:nostr[oa]|noss[oa])\b"
     r"|我们(?:俩|两个)?的|우리\s*(?:거|것|꺼)\w*", " ours ", _I),
    (r"\bnotre\b|\bnos\b(?=\s+[a-zà-ÿ])|\bnuestr[oa]s?\b(?=\s+[a-zá-ú])|\bunser(?:e|en|em)?\b(?=\s+[a-zäöü])",
     " our ", _I),
    (r"\bà\s+(?:elle|lui)\b|\ble\s+sien\b|\bla\s+sienne\b|\b(?:es|era)\s+suy[oa]\b|\bde\s+(?:ella|él)\b"
     r"|\bdi\s+(?:lei|lui)\b|\b(?:è|é)\s+su[oa]\b|\bdele\b|\bdela\b|他的|她的", " his ", _I),
    # Chinese "我和X的" / "X和Y的": owners together
    (rf"我\s*(?:和|跟|与)\s*{_CJK_W}\s*(?:两个人|俩|两个|一起)?的", " mine and \\1's ", 0),
    (rf"{_CJK_W}\s*(?:和|跟|与)\s*我\s*(?:两个人|俩|两个|一起)?的", " \\1's and mine ", 0),
    (rf"{_CJK_W}\s*(?:和|跟|与)\s*{_CJK_W}\s*(?:两个人|俩|两个|一起)?的", " \\1's and \\2's ", 0),
    (r"不是|并不是|并非", " not ", 0),
    (r"(?:제|내)\s*(?:거|것|꺼)\s*(?:가\s*)?아니\w*", " not mine ", 0),
    (r"(?<![\w])([A-Za-z][\w\-]*)\s*(?:씨\s*)?(?:거|것|꺼)\s*(?:가\s*)?아니\w*", " not \\1's ", 0),
    # "my" before a noun: French ma/mon/mes after a word that takes a noun, Spanish mi
    (r"\b(c'?est|c'était|est|dans|sur|avec|pour|de|à|et)\s+(?:ma|mon|mes)\s+(?=[a-zà-ÿ])", "\\1 my ", _I),
    (r"^\s*(?:mon|mes)\s+(?=[a-zà-ÿ])|^\s*ma\s+(?=(?!è\b|e\b|lo\b|la\b|non\b|io\b|il\b|poi\b|forse\b|sì\b|no\b|adesso\b|ora\b|in\b)[a-zà-ÿ])", " my ", _I),
    (r"\b(es|era|fue|son|de|con|en|y)\s+mi\s+(?=[a-záéíóúñ])", "\\1 my ", _I),
    # a word after the clitic "lo" is a verb, not a name ("lo leo todas las noches")
    (r"\b([Ll]o)\s+(?!(?:mi[oa]|m[ií][oa]|suy[oa]|tuy[oa]|nuestr[oa]|de|di|a|que|è|es|uses|hace)\b)[a-záéíóúñàèìòù]+\b", "\\1 hace", 0),
    # --- words that look like names: rewritten first -----------------------------------
    (r"\bgafas\s+de\s+sol\b", "sunglasses", _I),
    (r"\bva\s+bene\b|\bbene\b", "ok", _I),
    (r"\bè\s+lì\b|\blì\b", "there", _I),
    (r"嘛", "", 0),
    (r"\bmais\b(?=\s+\w)", "but", _I),
    (r"\bnão\b", "no", _I),
    (r"^\s*jo\s*,(?=\s*(?:das|des|ist|gehört|klar|genau|sicher))", "yes,", _I),  # German "jo" = yes
    (r"\bja\b(?=\s*,)", "yes", 0),
    (r"\b((?i:i|you|he|she|we|they|it|who|that|this)\s+)will\b(?=\s+[a-z])", "\\1shall", 0),
    (r"\b(?:mis|mes|meine|mein|i\s+miei|le\s+mie|meus|minhas)\b(?=\s+[^\W\d_])", "my", _I),
    # --- I don't know -------------------------------------------------------------------
    (r"\bkeine\s+ahnung\b|\bweiß\s+(?:ich\s+)?nicht\b|\bweiss\s+(?:ich\s+)?nicht\b", " no idea ", _I),
    (r"\bni\s+idea\b|\bno\s+(?:lo\s+)?sé\b|\bno\s+tengo\s+ni\s+idea\b", " no idea ", _I),
    (r"\baucune\s+idée\b|\bje\s+(?:ne\s+)?sais\s+pas\b|\bj'?sais\s+pas\b", " no idea ", _I),
    (r"\bnon\s+(?:lo\s+)?so\b|\bnão\s+sei\b|\bno\s+sei\b|\bnon\s+ne\s+ho\s+idea\b", " no idea ", _I),
    (r"不知道|不清楚|不晓得|모르겠\w*|몰라\w*|모릅니다", " no idea ", 0),
    # --- hedges ---------------------------------------------------------------------------
    (r"\bich\s+glaube\b|\bich\s+denke\b|\bvermutlich\b|\bwahrscheinlich\b|\bwohl\b", " i think ", _I),
    (r"\bcreo\s+que\b|\bme\s+parece\s+que\b|\bseguramente\b|\bquizás?\b|\bigual\b", " i think ", _I),
    (r"\bje\s+crois\s+que\b|\bje\s+pense\s+que\b|\bça\s+doit\s+être\b|\bpeut-être\b", " i think ", _I),
    (r"\bpenso\s+che\b|\bcredo\s+che\b|\bforse\b|\bacho\s+que\b|\btalvez\b", " i think ", _I),
    (r"我觉得|我想|可能|应该|大概|아마|같아요", " i think ", 0),
    # --- everyone ---------------------------------------------------------------------------
    (r"\b(?:uns\s+)?allen\b|\bfür\s+alle\b|\bvon\s+allen\b|\bder\s+ganzen\s+familie\b", " everyone's ", _I),
    (r"\bde\s+todos\b|\bde\s+la\s+casa\b|\bpara\s+todos\b|\bde\s+tod[oa]s\s+nosotr[oa]s\b", " everyone's ", _I),
    (r"\bà\s+tout\s+le\s+monde\b|\bà\s+tous\b|\bpour\s+tout\s+le\s+monde\b|\bcommun\b", " everyone's ", _I),
    (r"\bdi\s+tutti\b|\bper\s+tutti\b", " everyone's ", _I),
    (r"大家的|大家|公用|共用|公共|모두의|다\s*같이|공용", " everyone's ", 0),
    # --- first-person possessives -> mine ---------------------------------------------------
    (r"\bmeins\b|\bmeine[sr]?\b(?=\s*[.!,;]|\s*$)|\bgehört\s+mir\b|\bist\s+mir\b", " mine ", _I),
    (r"\bà\s+moi\b|\ble\s+mien\b|\bla\s+mienne\b|\bles\s+miens\b|\bles\s+miennes\b", " mine ", _I),
    (rf"(?<!de\s)\b(?i:{_COPULA})\s+{_MINE_WORDS}\b", " it's mine ", 0),
    (rf"^\s*{_MINE_WORDS}\b", " mine ", 0),
    (r"\b(?:el|la|lo|il|o|a)\s+(?:mío|mía|mio|mia|meu|minha)\b", " mine ", _I),
    (r"\bmío\b|\bmía\b", " mine ", _I),
    (r"\be\s+di\b", " and ", _I),
    (r"我自己的|我的", " mine ", 0),
    (r"(?:내|제|나의|저의)\s*(?:거|것|꺼)\w*", " mine ", 0),
    # --- named possessives -> "X's" ---------------------------------------------------------
    (r"\b(?:(?:es|era|c'?est|è|é)\s+)?(?:de|à|di|da|do)\s+my\s+([^\W\d_]+)", " it's my \\1's ", _I),
    (rf"\b(?:c'?est\s+)?à\s+{_W}\s+(?:et|and)\s+(?:à\s+)?{_W}", " it's \\1's and \\2's ", _I),
    (rf"\b(?:es\s+)?de\s+{_W}\s+(?:y|and)\s+(?:de\s+)?{_W}", " it's \\1's and \\2's ", _I),
    (rf"\b(?:c'?est\s+)?(?:à|de|di)\s+{_W}\s+(?:ou|o|or|oder)\s+(?:à\s+|de\s+|di\s+)?{_W}",
     " it's \\1's or \\2's ", _I),
    (rf"\b(?:du|de\s+la|des)\s+(?:professeure?|prof|docteure?|dr\.?|madame|monsieur)\s+{_W}", " \\1's ", _I),
    (r"\bc'?\s*est\s+(?:celui|celle)\s+d[e']\s*", " it's of ", _I),
    (rf"\b(?:celui|celle)\s+d[e']\s*{_W}", " \\1's ", _I),
    (rf"\b(?:c'?est|il\s+est|elle\s+est|c)\s+à\s+{_W}", " it's \\1's ", _I),
    (rf"(?:^|(?<=[\s,]))à\s+{_W}", " \\1's ", _I),
    (rf"\bd'\s*{_W}", " \\1's ", _I),
    (rf"\b(?:es|era|fue|son|sea|é|è|era)\s+(?:de|di|da|do)\s+{_W}", " it's \\1's ", _I),
    (rf"(?:^|(?<=[\s,¿¡]))(?:de|di|da|do)\s+{_W}", " \\1's ", 0),
    (rf"(?:^|(?<=[\s,¿¡]))(?:De|Di)\s+{_W}", " \\1's ", 0),
    (r"(?<![\w])([A-Za-z][\w\-]*|[\u3040-\u30ff\u4e00-\u9fff]+?)\s*(?:씨\s*)?(?:거|것|꺼)(?:예요|에요|야|다|임|이에요|일)?", " \\1's ", 0),
    (r"([A-Za-z][\w\-]*|my\s+\w+)\s*的(?![^。.!！]*[?？])", " \\1's ", 0),
    (r"\s(?:ou|oder|o)\s(?=[^\W\d_])", " or ", 0),
]  # fmt: skip

_COMPILED: list[tuple[re.Pattern[str], str]] = [(re.compile(p, f), r) for p, r, f in _TABLE]

#: German "gehört X" / "gehört nicht X, sondern Y": belongs to.
_GEHOERT = re.compile(
    rf"\bgehört\s+(?:(?:es|das|der|die|den|wohl|eigentlich|jetzt)\s+)*(nicht\s+)?{_W}", _I
)
_GERMAN_GENITIVE = re.compile(
    r"\b(?:(?:das|der|die|es)\s+)?(?:ist|war)\s+(?:(?:mal|früher|eigentlich|doch|wohl|ja)\s+)*"
    r"([A-Z][a-z]+s)\b"
)

# Discourse words, verbs and tense of other languages, into English.
_DISCOURSE: list[tuple[re.Pattern[str], str]] = [
    (re.compile(p, f), r)
    for p, r, f in [
        # deferral (before the hedges: "Ken应该知道" is whom to ask, not "I think")
        (r"\b(?:frag|frage|fragt|fragen\s+sie)\s+(?:(?:doch|mal|lieber|besser|am\s+besten|einfach|halt)\s+)*(?:bei\s+)?(?!nicht\b)",
         " ask ", _I),
        (rf"\b(?:bei\s+)?{_W}\s+(?:fragen|nachfragen)\b", " ask \\1 ", _I),
        (rf"\bdas\s+weiß\s+(?:nur\s+)?{_W}|{_W}\s+(?:müsste|sollte|dürfte)\s+(?:es|das)\s+wissen",
         " \\1\\2 would know ", _I),
        (r"\b(?:demande|demandez|demander|demandes)\s+(?:le\s+|lui\s+|plutôt\s+|donc\s+)?(?:à|a|au)\s+"
         r"|\bvoi[sr]\s+avec\b|\bvoyez\s+avec\b", " ask ", _I),
        (rf"{_W}\s+(?:doit|devrait|pourrait|pourra)\s+(?:le\s+|te\s+|vous\s+)?(?:savoir|dire)\b",
         " \\1 would know ", _I),
        (r"\bpreg[uú]nta(?:le|les|selo|sela|lo|la)?\s+(?:a|al)\b|\bpreg[uú]nta(?:le|selo)\b"
         r"|\bhabla\s+con\b|\b(?:hay|tienes|tendrías)\s+que\s+preguntar(?:le|selo)?\s+a\b"
         r"|\bchied(?:i|ilo|ere|iglielo)\s+a\b|\bpergunt[ae]\s+(?:para\s+)?(?:ao?|à)\b", " ask ", _I),
        (rf"{_W}\s+(?:lo\s+sa|lo\s+sabe|lo\s+sabrá|saprà|sabrá|debe\s+saber|dovrebbe\s+saperlo|deve\s+saber)\b",
         " \\1 would know ", _I),
        (r"(?:去|你)?(?:问一下|问问|问下|问|問)\s*", " ask ", 0),
        (rf"(?!我|你|谁|不){_CJK_W}\s*(?:应该|可能|肯定|一定|也许)?(?<!不)知道", " \\1 would know ", 0),
        (r"([A-Za-z][A-Za-z\-]*)\s*(?:씨)?(?:이|가)?\s*알\s*(?:거예요|거야|걸요|겁니다|아요|아)", " \\1 would know ", 0),
        # corrections of more languages
        (r"\benfin\s+non\b|\bah\s+non\b|\beuh\s+non\b|\bnon\s+non\b|\bnon\s+pardon\b|\bje\s+veux\s+dire\b"
         r"|\bou\s+plutôt\b|\ben\s+fait\s+non\b|\boh\s+non\b", " no wait ", _I),
        (r"\b(?:äh\w*\s+|oh\s+|ach\s+)?nein,?\s+(?:warte|moment|doch\s+nicht|sorry|quatsch)\b"
         r"|\bmoment(?:\s+mal)?\b|\bich\s+meine\b|\bbeziehungsweise\b|\bbzw\b", " no wait ", _I),
        (r"\bno,?\s+espera\b|\bespera,?\s+no\b|\bmejor\s+dicho\b|\bquiero\s+decir\b|\bah\s+no\b"
         r"|\bo\s+sea\b|\bdigo\b|\bcioè\b|\bvolevo\s+dire\b|\bno\s+aspetta\b|\baliás\b"
         r"|\bou\s+melhor\b", " no wait ", _I),
        (r"不对|不是不是|我是说|哦不|噢不|应该说|说错了|搞错了", " no wait ", 0),
        (r"あ、違う|違った|間違えた|やっぱり|ごめん、|아\s*참|아니\s*아니|아,?\s*아니", " no wait ", 0),
        # hand-overs to the responder ("Camille me l'a prêté", "Leo me lo prestó", "Schmidt hat es mir geschenkt")
        (rf"{_W}\s+(?:qui\s+)?(?:me|m')\s*l['’]?\s*a\s+(?:prêtée?|passée?|filée?|laissée?\s+(?:un\s+moment|quelques\s+jours))",
         " \\1 lent it to me ", _I),
        (rf"{_W}\s+(?:qui\s+)?(?:me|m')\s*l['’]?\s*a\s+(?:donnée?|offerte?|laissée?|vendue?|léguée?|ramenée?)",
         " \\1 gave it to me ", _I),
        (rf"\bme\s+l[oa]\s+(?:prestó|ha\s+prestado|dejó|prestaste)\s+{_W}", " \\1 lent it to me ", _I),
        (rf"{_W}\s+me\s+l[oa]\s+(?:prestó|ha\s+prestado|dejó)", " \\1 lent it to me ", _I),
        (rf"\bme\s+l[oa]\s+(?:regaló|dio|dieron|regalaron|ha\s+regalado|vendió)\s+{_W}", " \\1 gave it to me ", _I),
        (rf"{_W}\s+me\s+l[oa]\s+(?:regaló|dio|ha\s+regalado|vendió)", " \\1 gave it to me ", _I),
        (rf"{_W}\s+(?:me\s+l'ha|mi\s+ha)\s+(?:prestato|prestata)", " \\1 lent it to me ", _I),
        (rf"{_W}\s+(?:me\s+l'ha|mi\s+ha)\s+(?:regalato|regalata|dato|data)", " \\1 gave it to me ", _I),
        (r"\b(?:hab|habe|hatte)\s+ich\s+(?:(?:es|das|ihn|sie|mir)\s+)*(?:[^\W\d_]+\s+){0,5}?(?:selbst\s+|selber\s+)?"
         r"(?:gekauft|bestellt|gemacht|gebaut|gestrickt|genäht)\b"
         r"|\bich\s+(?:hab|habe)\s+(?:(?:es|das|ihn|sie|mir)\s+)*(?:[^\W\d_]+\s+){0,4}?(?:gekauft|bestellt|gemacht)\b",
         " I bought it ", _I),
        (rf"\b(?:je\s+l['’]?\s*ai|j['’]?\s*ai)\s+acheté\w*\s+(?:ça|ceci|cela|le|la)?\s*pour\s+{_W}", " bought it for \\1 ", _I),
        (r"\b(?:je\s+l['’]?\s*ai|j['’]?\s*ai)\s+(?:(?:moi-même|acheté\s+ça)\s+)?(?:acheté|achetée|commandé|commandée|fait|faite|eu|eue)\b"
         r"|\bmoi\s+qui\s+l['’]?\s*ai\s+acheté", " I bought it ", _I),
        (r"\b(?:me\s+)?l[oa]\s+(?:compré|he\s+comprado|hice)(?:\s+yo)?\b|\bl'ho\s+(?:comprato|comprata|preso|presa)\b"
         r"|\bcomprei\b|我自己(?:花钱)?买的|我买的|自分で買った|私が買った|僕が買った|俺が買った|제가\s*샀\w*|내가\s*샀\w*",
         " I bought it ", _I),
        (rf"(?:{_CJK_W}\s*)?(?:借给我|借我)的?", " \\1 lent it to me ", 0),
        (rf"(?:{_CJK_W}\s*)?(?:送给我|送我|给我)的?", " \\1 gave it to me ", 0),
        (rf"(?:是)?{_CJK_W}\s*送的", " present from \\1 ", 0),
        (r"(\S+?)(?:に|から)(?:もらった|貰った|もらいました|いただいた)", " \\1 gave it to me ", 0),
        (r"(\S+?)が(?:くれた|くれました)", " \\1 gave it to me ", 0),
        (r"もらった|貰った|もらいました|いただいた", " I got it, mine ", 0),
        (rf"\b(?:regalo|cadeau|geschenk|regalo)\s+(?:de|d'|di|von)\s*{_W}", " present from \\1 ", _I),
        (rf"\b(?:regalo|cadeau|geschenk)\s+(?:para|pour|per|für|fuer)\s+{_W}", " present for \\1 ", _I),
        (r"\s(?:para|pour|für)\s+(?=[A-Z])", " for ", 0),
        (r"\b(?:hab|habe|hatte)\s+ich\s+(?:(?:es|das|ihn|sie)\s+)?(?:[^\W\d_]+\s+){0,4}?(?:bekommen|gekriegt|geerbt)\b"
         r"|\bich\s+(?:hab|habe)\s+(?:(?:es|das|ihn|sie)\s+)?(?:[^\W\d_]+\s+){0,4}?(?:bekommen|gekriegt|geerbt)\b"
         r"|(?:我)?(?:收到|拿到|得到)的", " I got it, mine ", _I),
        (r"\bnimmt\b|\bträgt\b|\bprend\b|\bporte\b|\blleva\b|\bporta\b", " takes ", _I),
        (r"(?:每天|天天|经常|常常|一直|总是)?(?:都|在|常)?用(?!的人)(?=这|那|它|。|$|\s)", " uses ", 0),
        (r"\b(?:ce\s+)?n['’]?\s*est\s+pas\b|\bc['’]?\s*est\s+pas\b", " it's not ", _I),
        # "so", "therefore"
        (r"\bdonc\b|\bpor\s+eso\b|\bentonces\b|\bquindi\b|\bdeshalb\b|\bdaher\b|所以|だから|그래서", " so ", _I),
        (r"\b(?:ach\s+)?(?:nee|nein),?\s+(?:warte|stimmt\s+nicht)\b|\bach\s+(?:nee|nein)\b"
         r"|\bstimmt\s+nicht\b|\bwarte\b|\bquatsch\b", " no wait ", _I),
        (r"\bbueno,?\s+no\b|\bperdona?\b|\bespera\b|\bay\s+no\b|\bperdón\b", " no wait ", _I),
        (r"\bnon,?\s+attends?\b|\battends?\b|\ben\s+fait\b|\bpardon\b", " no wait ", _I),
        (r"\baspetta\b|\banzi\b|\bespera\s+aí\b|\bquer\s+dizer\b", " no wait ", _I),
        (r"じゃなくて|ではなくて|じゃなかった|いや、|いや違う|不对|不是不是|아니\s*아니|아니다", " no wait ", 0),
        # contrast and concession
        (r"\bsondern\b|\bsino\b|\bbensì\b|\bmas\s+sim\b", " but ", _I),
        (r"\baber\b|\bpero\b|\bmais\b|\bmas\b|\bporém\b|\bperò\b|\btuttavia\b|\bjedoch\b|\ballerdings\b"
         r"|\bcependant\b|\bpourtant\b|\btoutefois\b|\bsin\s+embargo\b|\bno\s+obstante\b", " but ", _I),
        (r"\b(c'?est|c'était|est|dans|sur|avec|pour|de|à|et)\s+(?:ma|mon|mes)\s+(?=[a-zà-ÿ])", "\\1 my ", _I),
        (r"\bma\b(?=\s+[a-zà-ÿ])", " but ", 0),
        (r"但是|可是|不过|但|하지만|그런데|근데|그렇지만|(?:^|(?<=[、。,.\s]))でも|しかし|였는데|이었는데", " but ", 0),
        (r"\bauch\s+wenn\b|\bobwohl\b|\baunque\b|\bbien\s+que\b|\bmême\s+si\b|\banche\s+se\b"
         r"|\bembora\b", " although ", _I),
        (r"虽然|雖然|尽管", " although ", 0),
        # tense
        (r"\bfrüher\b|\bantes\b|\bavant\b|\bprima\b|\bantigamente\b", " used to be ", _I),
        (r"\bjetzt\b|\bahora\b|\bmaintenant\b|\bora\b|\badesso\b|\bagora\b", " now ", _I),
        (r"以前|过去|原来|예전엔|예전에는|예전에|원래는|전에는", " used to be ", 0),
        (r"现在|如今|지금은|지금", " now ", 0),
        (r"\bwar\s+das\b|\bwar\s+es\b|\bera\b|\bc'était\b|\bétait\b", " was ", _I),
        # deferral
        (r"\bfrag(?:e|t)?\b(?!\s+nicht)", " ask ", _I),
        (r"\bpregúnta(?:le|les)?\s+a\b|\bpregunta\s+a\b|\bpregúntale\b", " ask ", _I),
        (r"\bdemande(?:z)?\s+à\b|\bdemande\b", " ask ", _I),
        (r"\bchiedi\s+a\b|\bchiedi\b|\bpergunta\s+(?:ao?|à)\b|\bpergunte\s+(?:ao?|à)\b", " ask ", _I),
        (rf"{_W}\s+(?:saura|sait|weiß\s+(?:es|das)|weiss\s+(?:es|das)|sabrá|sabe|saprà|sa)\b",
         " \\1 would know ", _I),
        (r"问问?|問", " ask ", 0),
        (rf"{_W}\s*(?:한테|에게|께)\s*물어\w*", " ask \\1 ", 0),
        # hand-overs
        (rf"\b(?:hat|habe|hab)\s+(?:es|ihn|sie|das|den|die)\s+{_W}\s+(?:geschenkt|gegeben|verkauft|vererbt|überlassen)",
         " gave it to \\1 ", _I),
        (rf"\b(?:hat|habe|hab)\s+{_W}\s+(?:es|ihn|sie|das|den|die)\s+(?:geschenkt|gegeben|verkauft)",
         " gave it to \\1 ", _I),
        (rf"\bvon\s+{_W}\s+(?:geliehen|ausgeliehen|geborgt)", " borrowed it from \\1 ", _I),
        (rf"\b(?:für|fuer)\s+{_W}\s+gekauft", " bought it for \\1 ", _I),
        (rf"\b(?:an|à)\s+{_W}\s+(?:verliehen|ausgeliehen)|\b(?:ai\s+)?prêté\s+à\s+{_W}", " lent it to \\1\\2 ", _I),
        (rf"\b(?:se\s+lo|se\s+la|lo|la)\s+(?:regalé|regaló|regalamos|di|dio|dimos|vendí|vendió|dejé|dejó)\s+a\s+{_W}",
         " gave it to \\1 ", _I),
        (rf"\b(?:regalé|regaló|di|dio|vendí|vendió)\s+(?:\w+\s+)?a\s+{_W}", " gave it to \\1 ", _I),
        (rf"\b(?:lo|la)\s+(?:compré|compramos|compró)\s+para\s+{_W}|\bcompr\w+\s+para\s+{_W}",
         " bought it for \\1\\2 ", _I),
        (rf"\bprestado\s+de\s+{_W}|\bme\s+lo\s+prestó\s+{_W}", " borrowed it from \\1\\2 ", _I),
        (rf"\b(?:l'|le\s+|la\s+)?(?:a|ai|avons|ont)\s+(?:donné|offert|vendu|passé|laissé)\s+à\s+{_W}",
         " gave it to \\1 ", _I),
        (rf"\b(?:donné|offert|vendu|laissé)\s+à\s+{_W}", " gave it to \\1 ", _I),
        (rf"\bacheté\s+(?:ça|ceci|cela|le|la|ce\s+\w+)?\s*pour\s+{_W}", " bought it for \\1 ", _I),
        (rf"\bemprunté\s+à\s+{_W}", " borrowed it from \\1 ", _I),
        (rf"\b(?:regalato|dato|venduto)\s+a\s+{_W}|\bcomprato\s+per\s+{_W}", " gave it to \\1\\2 ", _I),
        (rf"从\s*{_CJK_W}(?:那里|那儿|那边)?借的?", " borrowed it from \\1 ", 0),
        (rf"借给(?:了)?\s*{_CJK_W}", " lent it to \\1 ", 0),
        (rf"(?:送给|给)(?:了)?\s*{_CJK_W}", " gave it to \\1 ", 0),
        (rf"(?:给|為|为)\s*{_CJK_W}\s*买", " bought it for \\1 ", 0),
        (r"(\S+?)が(\S+?)に(?:あげた|あげました|譲った|譲りました|くれた|売った|プレゼントした)",
         " \\1 gave it to \\2 ", 0),
        (r"(\S+?)に(?:あげた|あげました|譲った|譲りました|売った|プレゼントした)", " gave it to \\1 ", 0),
        (r"(\S+?)(?:から|に)借りた", " borrowed it from \\1 ", 0),
        (r"(\S+?)に貸した|(\S+?)に貸して", " lent it to \\1\\2 ", 0),
        (r"(\S+?)のために買った", " bought it for \\1 ", 0),
        # use (is not ownership)
        (r"\bbenutzt\b|\bbenützt\b|\bbraucht\b|\busa\b|\butiliza\b|\butilise\b|\busa\b|\busano\b",
         " uses ", _I),
        (r"使ってる|使っている|使ってます|使う|用的|在用|经常用|常用|쓰는|써요", " uses ", 0),
    ]
]  # fmt: skip


#: German hand-overs to the responder: "Schmidt hat es mir geschenkt", "Das hat Schmidt mir
#: geliehen", "Hat mir Ben geschenkt" (the giver is the one word that is not a pronoun).
_GERMAN_TO_ME = re.compile(
    r"(?:\b([^\W\d_][\w\-]*)\s+)?\b(?:hat|hatte|haben)\s+(?:(es|das|ihn|sie|den|die|mir)\s+)?"
    r"(?:([^\W\d_][\w\-]*)\s+)?(?:(?:es|das|ihn|sie|mir)\s+)?(?:[^\W\d_]+\s+){0,3}?"
    r"(geliehen|ausgeliehen|geborgt|geschenkt|gegeben|vererbt|überlassen|vermacht|verkauft|mitgebracht)\b",
    _I,
)
_GERMAN_NOT_GIVER = frozenset("es das ihn sie den die der mir dies dieses er ich wir".split())


def _german_to_me(m: re.Match[str]) -> str:
    if "mir" not in m.group(0).casefold().split():
        return m.group(0)
    words = [w for w in (m.group(1), m.group(3)) if w and w.casefold() not in _GERMAN_NOT_GIVER]
    pronoun = [w for w in (m.group(1), m.group(3)) if w and w.casefold() in ("er", "sie")]
    giver = words[0] if words else (pronoun[0] if pronoun else "someone")
    verb = m.group(4).casefold()
    lent = verb in ("geliehen", "ausgeliehen", "geborgt")
    return f" {giver} {'lent' if lent else 'gave'} it to me "


def _gehoert(m: re.Match[str]) -> str:
    neg, who = m.group(1), m.group(2)
    if who.lower() in ("mir", "uns"):
        return " belongs to me " if who.lower() == "mir" else " ours "
    return f" belongs to {'not ' if neg else ''}{who} "


_MY_RELATION = re.compile(
    rf"\b(?:meiner|meinem|meinen|meine|mein|mi|mis|ma|mon|mes|mia|mio|il\s+mio|la\s+mia|meu|"
    rf"minha|o\s+meu|a\s+minha)\s+({_REL_ALT})(s?)\b",
    _I,
)
_RELATION_GENITIVE = re.compile(rf"\b({_REL_ALT})s\b", _I)
_CJK_MY_RELATION = re.compile(rf"(?:我的?|我们的?|(?:내|제|우리)\s*)({_CJK_REL_ALT})")
_TAG_QUESTION = re.compile(r",?\s*(?:non|nicht|oder|no|right|ne|じゃない)\s*\?", _I)


def _my_relation(m: re.Match[str]) -> str:
    return f" my {RELATION_WORDS[m.group(1).casefold()]}{m.group(2) and chr(39) + 's'} "


def to_english(text: str) -> str:
    """``text`` with the possessives, discourse words and hand-over verbs of other languages
    written in the English the rules read (see the module docstring)."""
    text = _TAG_QUESTION.sub(" ", text)
    text = _MY_RELATION.sub(_my_relation, text)
    text = _RELATION_GENITIVE.sub(lambda m: f" {RELATION_WORDS[m.group(1).casefold()]}'s ", text)
    text = _CJK_MY_RELATION.sub(lambda m: f" my {_CJK_RELATIONS[m.group(1)]} ", text)
    text = re.sub(r"\bno\s+(?=(?:es|era|son|è|é|fue|está)\b)", " not ", text, flags=_I)
    text = _GERMAN_TO_ME.sub(_german_to_me, text)
    for pattern, repl in _DISCOURSE:
        text = pattern.sub(repl, text)
    text = _GEHOERT.sub(_gehoert, text)
    text = _GERMAN_GENITIVE.sub(
        lambda m: f"it {'was' if 'war' in m.group(0) else 'is'} {m.group(1)[:-1]}'s", text
    )
    text = re.sub(r"\b(?:und|et|y|e)\s+(mir|moi|mí|me)\b", " and me ", text, flags=_I)
    text = re.sub(r"\bund\b|\bet\b|\by\b", " and ", text)
    for pattern, repl in _COMPILED:
        text = pattern.sub(repl, text)
    # Japanese: a romaji possessive ("Sasaki no desu") and the words the English reader lacks.
    text = re.sub(r"(\S)\s+no\s+(?=desu|da\b|dayo|yo\b|mono)", "\\1's ", text)
    text = re.sub(r"なんだ|だったけど|だった", "", text)
    for word, english in _CJK_RELATIONS.items():
        text = text.replace(word, f" {english} ")
    return re.sub(r"[ \t]{2,}", " ", text)
