-- A real LSP client: Neovim's built-in one (0.7) starts `ksmc lsp`, opens a model with an error,
-- and checks the diagnostics and a hover it reads back. Run by ctest (tests/lsp/CMakeLists.txt):
--   KSMC=path/to/ksmc KSMC_NVIM_FILE=tests/lsp/nvim/model.mln nvim --headless -u NONE -i NONE -n \
--     -c "luafile tests/lsp/nvim_test.lua"
-- Exits 0 when every check passes, else 1 with the reason on stderr.
local function fail(msg)
  io.stderr:write("nvim_test: " .. msg .. "\n")
  vim.cmd("cquit 1")
end

local ksmc = os.getenv("KSMC")
local file = os.getenv("KSMC_NVIM_FILE")
if not ksmc or not file then fail("set KSMC and KSMC_NVIM_FILE") end

vim.cmd("edit " .. vim.fn.fnameescape(file))
local bufnr = vim.api.nvim_get_current_buf()
local client_id = vim.lsp.start_client({
  name = "ksmc",
  cmd = { ksmc, "lsp" },
  root_dir = vim.fn.fnamemodify(file, ":p:h"),
})
if not client_id then fail("could not start ksmc lsp") end
vim.lsp.buf_attach_client(bufnr, client_id)

local got = vim.wait(10000, function() return #vim.diagnostic.get(bufnr) > 0 end, 20)
if not got then fail("no diagnostics within 10 s") end
local d = vim.diagnostic.get(bufnr)[1]
-- 0-based line 4, the column of the end of the line where ')' is missing.
if d.lnum ~= 4 then fail("diagnostic on line " .. d.lnum .. ", expected 4: " .. d.message) end
if d.severity ~= vim.diagnostic.severity.ERROR then fail("not an error: " .. d.message) end
if not d.message:find("expected ')'", 1, true) then fail("unexpected message: " .. d.message) end

local client = vim.lsp.get_client_by_id(client_id)
local params = { textDocument = { uri = vim.uri_from_bufnr(bufnr) }, position = { line = 2, character = 2 } }
local reply = client.request_sync("textDocument/hover", params, 10000, bufnr)
if not reply or reply.err or not reply.result then fail("no hover reply") end
local value = reply.result.contents.value
if not value:find("smokes(person)", 1, true) then fail("hover says: " .. value) end

io.stdout:write("nvim_test: diagnostic '" .. d.message .. "' at " .. d.lnum .. ":" .. d.col ..
  "; hover '" .. value:gsub("\n", " ") .. "'\n")
client.stop()
vim.cmd("qall!")
