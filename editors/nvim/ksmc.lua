-- Neovim (0.7+) configuration for ksmc: filetypes for .mln and .db, and one `ksmc lsp` per root
-- folder, started with the built-in LSP client. Load it from your init.lua:
--   dofile("/path/to/ksmc/editors/nvim/ksmc.lua")
-- Options: vim.g.ksmc_cmd (default "ksmc"), vim.g.ksmc_dialect ("alchemy" or "pracmln"),
-- vim.g.ksmc_model (the model of .db files that name none, relative to the root folder).
vim.filetype.add({ extension = { mln = "mln", db = "mlndb" } })

local clients = {} -- root folder -> client id

local function root_dir(file)
  local dir = vim.fn.fnamemodify(file, ":p:h")
  local git = vim.fn.finddir(".git", dir .. ";")
  if git ~= "" then return vim.fn.fnamemodify(git, ":p:h:h") end
  return dir
end

vim.api.nvim_create_autocmd("FileType", {
  pattern = { "mln", "mlndb" },
  callback = function(args)
    local root = root_dir(vim.api.nvim_buf_get_name(args.buf))
    local id = clients[root]
    if not id or not vim.lsp.get_client_by_id(id) then
      id = vim.lsp.start_client({
        name = "ksmc",
        cmd = { vim.g.ksmc_cmd or "ksmc", "lsp" },
        root_dir = root,
        init_options = { dialect = vim.g.ksmc_dialect or "alchemy", model = vim.g.ksmc_model },
      })
      clients[root] = id
    end
    if id then vim.lsp.buf_attach_client(args.buf, id) end
    vim.bo[args.buf].commentstring = "// %s"
  end,
})
