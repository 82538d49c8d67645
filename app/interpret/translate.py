"""The common words of routing in other major languages, rewritten in English before the readers run.

Only the vocabulary the readers key on is covered (days, vehicles, start, return, capacity, visit, before,
shortest); place names are left alone. A configured LLM interpreter handles full sentences.
"""

from __future__ import annotations

import re

WORDS: dict[str, str] = {
    # Spanish
    "días": "days",
    "dias": "days",
    "día": "day",
    "dia": "day",
    "vehículos": "vehicles",
    "vehículo": "vehicle",
    "camiones": "trucks",
    "camión": "truck",
    "desde": "from",
    "salir de": "leave from",
    "volver a": "return to",
    "regresar a": "return to",
    "capacidad": "capacity",
    "visitar": "visit",
    "antes de": "before",
    "más corto": "shortest",
    "más corta": "shortest",
    "ruta": "route",
    "rutas": "routes",
    "almacén": "warehouse",
    "ciudades": "cities",
    "cada": "each",
    "como máximo": "at most",
    "como mínimo": "at least",
    "máximo": "at most",
    # French
    "jours": "days",
    "jour": "day",
    "véhicules": "vehicles",
    "véhicule": "vehicle",
    "camions": "trucks",
    "depuis": "from",
    "partir de": "leave from",
    "retour à": "return to",
    "revenir à": "return to",
    "capacité": "capacity",
    "visiter": "visit",
    "avant": "before",
    "le plus court": "shortest",
    "entrepôt": "warehouse",
    "dépôt": "depot",
    "villes": "cities",
    "chaque": "each",
    "et": "and",
    "au maximum": "at most",
    "au plus": "at most",
    "au moins": "at least",
    # German
    "tage": "days",
    "tagen": "days",
    "tag": "day",
    "fahrzeuge": "vehicles",
    "fahrzeug": "vehicle",
    "lkws": "trucks",
    "lkw": "truck",
    "ab": "from",
    "von": "from",
    "zurück nach": "return to",
    "kapazität": "capacity",
    "besuchen": "visit",
    "vor": "before",
    "kürzeste": "shortest",
    "lager": "warehouse",
    "städte": "cities",
    "jeden": "each",
    "und": "and",
    "höchstens": "at most",
    "mindestens": "at least",
    # Italian
    "giorni": "days",
    "giorno": "day",
    "veicoli": "vehicles",
    "veicolo": "vehicle",
    "camion": "trucks",
    "partenza da": "leave from",
    "ritorno a": "return to",
    "capacità": "capacity",
    "visitare": "visit",
    "prima di": "before",
    "più breve": "shortest",
    "magazzino": "warehouse",
    "città": "cities",
    "al massimo": "at most",
    "almeno": "at least",
    # Portuguese
    "veículos": "vehicles",
    "veículo": "vehicle",
    "caminhões": "trucks",
    "capacidade": "capacity",
    "antes": "before",
    "mais curto": "shortest",
    "armazém": "warehouse",
    "cidades": "cities",
    "no máximo": "at most",
    "pelo menos": "at least",
}
_PATTERN = re.compile(r"\b(" + "|".join(sorted(map(re.escape, WORDS), key=len, reverse=True)) + r")\b", re.IGNORECASE)
_FOREIGN_HINT = re.compile(
    r"[àâäçéèêëîïñóôöúûüß]|\b(?:desde|depuis|jours|días|tage|giorni|und|et|y|von)\b", re.IGNORECASE
)


def to_english(text: str, keep: set[str] | None = None) -> str:
    """The text with the routing vocabulary of other languages in English (unchanged if already English);
    words in `keep` (the places' own names) are never translated."""
    if not _FOREIGN_HINT.search(text):
        return text
    kept = {k.casefold() for k in keep or set()}
    names = [k for k in sorted(keep or set(), key=len, reverse=True) if " " in k.strip()]
    inside: set[int] = set()  # "Almacén Central": a word of a place's name stays as the name has it
    for name in names:
        for hit in re.finditer(rf"(?<!\w){re.escape(name)}(?!\w)", text, re.IGNORECASE):
            inside.update(range(hit.start(), hit.end()))

    def swap(match: re.Match[str]) -> str:
        word = match.group(0)
        if word.casefold() in kept or match.start() in inside:
            return word
        if word[:1].isupper() and len(word) > 1 and word.lower() not in ("y", "et", "und"):
            # a capitalised word may be a place ("Vor", "Ab"), but sentence-initial words are common too
            return WORDS[word.lower()].capitalize() if word.lower() in WORDS else word
        return WORDS.get(word.lower(), word)

    return _PATTERN.sub(swap, text)
