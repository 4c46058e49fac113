-- Pandoc Lua filter used by derivations.publish for every output format.
--
-- html:  display math is wrapped in <span class="display-equation"> for numbering;
--        pandoc --sandbox refuses to read figure files, so --embed-resources could
--        not inline them; this filter reads each figure (relative paths under the
--        Markdown's folder only) into the media bag, from which pandoc embeds it.
-- all:   \left\lVert ... \right\rVert is written \lVert ... \rVert (see Math below).
-- latex: display math becomes a numbered equation environment (the typst and
--        HTML outputs number display equations too), and SVG figures point at
--        the PDF conversions that derivations.publish writes next to the .tex.

local function check_src(src)
  if src:match("^%a[%w+.-]*:") then
    error("figure '" .. src .. "': only relative file paths under the Markdown's folder "
      .. "are accepted (no URLs), so that the outputs fetch nothing")
  end
  if src:sub(1, 1) == "/" or src:match("%.%.") then
    error("figure '" .. src .. "': use a relative path under the Markdown's folder "
      .. "(no leading '/', no '..')")
  end
end

local MIME = {
  svg = "image/svg+xml", png = "image/png", jpg = "image/jpeg",
  jpeg = "image/jpeg", pdf = "application/pdf", gif = "image/gif",
}

function Image(img)
  check_src(img.src)
  if FORMAT:match("html") then
    local f = io.open(img.src, "rb")
    if not f then
      error("figure '" .. img.src .. "' not found (paths are relative to the Markdown's folder)")
    end
    local data = f:read("a")
    f:close()
    local ext = img.src:match("%.(%w+)$") or ""
    pandoc.mediabag.insert(img.src, MIME[ext:lower()] or "application/octet-stream", data)
  elseif FORMAT:match("latex") then
    img.src = img.src:gsub("%.[sS][vV][gG]$", ".pdf")
  end
  return img
end

function Math(m)
  -- texmath turns \left\lVert x \right\rVert_2 into a bare ‖x‖ with the subscript set
  -- below (typst) or loose (MathML); \lVert x \rVert_2 converts right everywhere.
  m.text = m.text:gsub("\\left%s*\\lVert", "\\lVert"):gsub("\\right%s*\\rVert", "\\rVert")
  if FORMAT:match("html") and m.mathtype == "DisplayMath" then
    -- a box to hang the CSS-counter equation number on
    return pandoc.Span({m}, {class = "display-equation"})
  end
  if FORMAT:match("latex") and m.mathtype == "DisplayMath" then
    return pandoc.RawInline("latex",
      "\\begin{equation}\n" .. m.text:gsub("^%s+", ""):gsub("%s+$", "") .. "\n\\end{equation}")
  end
  return m
end
