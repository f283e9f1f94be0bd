// The lesson link from a teacher's choices, and what it will show, both from the URL
// schema (web/src/url/state.ts): the link is formatState() of the schema's own values, so
// the fields it sets (hide, lock, lang, large, palette, prose, controls) have one home.
import { formatState, parseState, type StateValues } from "../../url/state";
import type { PaletteName } from "../../ui/palette";

/** What the builder's form holds. */
export interface LessonChoices {
  /** cell ids to hide, in the notebook's order */
  hide: readonly string[];
  /** LOCK_GROUPS names first, then pysim's names, in the order offered */
  lock: readonly string[];
  /** the link's language tag (the builder starts from the page's) */
  lang: string;
  large: boolean;
  palette: PaletteName;
  prose: boolean;
  controls: boolean;
}

export function defaultChoices(lang: string): LessonChoices {
  return { hide: [], lock: [], lang, large: false, palette: "normal", prose: true, controls: true };
}

/** The schema's values a lesson link carries: the defaults, and the teacher's choices. */
export function lessonValues(c: LessonChoices): StateValues {
  const base = parseState("", { cellIds: [] }).values;
  return {
    ...base, hide: [...c.hide], lock: [...c.lock], lang: c.lang,
    large: c.large, palette: c.palette, prose: c.prose, controls: c.controls,
  };
}

/** The link: the page's address (origin and path, no query) and the choices' query. */
export function lessonLink(page: string, c: LessonChoices): string {
  return page + formatState(lessonValues(c));
}

export interface CellEntry { id: string; title: string; n: number }

/** What a student opening the link sees: the preview's content, in data. */
export interface Preview {
  shown: CellEntry[];
  hidden: CellEntry[];
  locked: string[];
  lang: string;
  large: boolean;
  palette: PaletteName;
  prose: boolean;
  controls: boolean;
}

/** The preview of `c` over the notebook's cells (numbered as the notebook numbers them). */
export function preview(cells: readonly { id: string; title: string }[], c: LessonChoices): Preview {
  const all = cells.map((cell, i) => ({ id: cell.id, title: cell.title, n: i + 1 }));
  const hide = new Set(c.hide);
  return {
    shown: all.filter((e) => !hide.has(e.id)), hidden: all.filter((e) => hide.has(e.id)),
    locked: [...c.lock], lang: c.lang, large: c.large, palette: c.palette, prose: c.prose, controls: c.controls,
  };
}
