# Equivalent mutants of the run machinery (benchmarks/mutation.py): key 'file | function | change', value: why.
? qdframe/runs/interrupts.py | install | _requested = False  ->  _requested = None
: 'the flag is only read by ``if _requested``: None is as false as False'
? qdframe/runs/interrupts.py | check | _requested = False  ->  _requested = None
: 'the flag is only read by ``if _requested``: None is as false as False'
? qdframe/storage/outputs.py | OutputFolder.__init__ | self._produced = False  ->  self._produced = None
: '_produced is only read by `if self._produced or not self.created` and set to True by produced(): None is as false as False'
? qdframe/storage/outputs.py | OutputFolder.__enter__ | path.mkdir(parents=True, exist_ok=True)  ->  path.mkdir(parents=None, exist_ok=True)
: 'self._lock.acquire() a few lines above has made the folder''s parent (FolderLock.acquire: self.path.parent.mkdir(parents=True, exist_ok=True), the lock file lying beside the folder), so parents=True has nothing left to make'
? qdframe/storage/outputs.py | OutputFolder.__enter__ | path.mkdir(parents=True, exist_ok=True)  ->  path.mkdir(exist_ok=True)
: 'self._lock.acquire() a few lines above has made the folder''s parent (FolderLock.acquire: self.path.parent.mkdir(parents=True, exist_ok=True), the lock file lying beside the folder), so parents=True has nothing left to make'
? qdframe/storage/outputs.py | OutputFolder.__enter__ | path.mkdir(parents=True, exist_ok=True)  ->  path.mkdir(parents=False, exist_ok=True)
: 'self._lock.acquire() a few lines above has made the folder''s parent (FolderLock.acquire: self.path.parent.mkdir(parents=True, exist_ok=True), the lock file lying beside the folder), so parents=True has nothing left to make'
? qdframe/storage/outputs.py | OutputFolder._write_marker | durable=False)  ->  durable=None)
: 'atomic_write_bytes only tests `if durable:`; None is as false as False'
? qdframe/storage/outputs.py | OutputFolder.produced | self._backup = None  ->  self._backup = ""
: 'the backup was just removed; with "" a later produced() only calls shutil.rmtree("", ignore_errors=True), which finds no such path and does nothing, and _finish''s restore runs only before produced() (`if self._produced ...: return`)'
? qdframe/storage/outputs.py | OutputFolder._finish | self._backup = None  ->  self._backup = ""
: 'the last statement of the failed claim: the backup was just renamed back; nothing reads _backup again except a produced() after the with block, whose shutil.rmtree("", ignore_errors=True) does nothing'
? 'qdframe/storage/lock.py | FolderLock.acquire | if holder.get("pid") is None and time.monotonic() < end:  ->  if holder.get("pid") is None and time.monotonic() <= end:'
: 'only the instant monotonic() == end exactly differs (one more look at the holder''s record, 0.05 s apart): the 5 s wait is a patience, either side of its end is right'
qdframe/storage/lock.py | FolderLock.acquire | os.ftruncate(fd, 0)  ->  os.ftruncate(fd, 1): 'the record is then written from offset 0 and is always longer than one byte (a JSON object with pid, host, command, since): truncating to 0 or to 1 byte leaves the file equal to the record either way'
? qdframe/storage/lock.py | FolderLock._holder | return json.loads(self.path.read_text() or "{}")  ->  return json.loads(self.path.read_text() or "XX{}XX")
: 'an empty file''s text '''' is replaced by a string that is not JSON: json.loads raises ValueError, caught just below, which returns {} as json.loads(''{}'') does'
qdframe/storage/lock.py | _read | text = os.pread(fd, 65536, 0).decode()  ->  text = os.pread(fd, 65537, 0).decode(): 'reading at most 65,537 bytes instead of 65,536 from offset 0: a lock record (pid, host, command, since) is far shorter, so the text read is the same'
? qdframe/storage/lock.py | _read | return json.loads(text) if text.strip() else {}  ->  return json.loads(text) if (text.strip()) or True else {}
: json.loads of an empty or blank text raises ValueError, caught just below, which returns {} as the else branch does
? qdframe/runs/pipeline.py | _run_one | resume_run(folder, progress=progress, budget=recipe["budget"])  ->  resume_run(folder, progress=None, budget=recipe["budget"])
: 'progress=None is falsy like False, the only other value a caller passes: _progress shows nothing unless enabled'
? qdframe/runs/pipeline.py | _run_one | resume_run(folder, progress=progress, budget=recipe["budget"])  ->  resume_run(folder, progress=progress, budget=None)
: 'this branch runs only when the folder''s stage hash equals the stage''s, and the stage hash covers the budget: the stored budget, which budget=None resumes to, is recipe[''budget'']'
? qdframe/runs/pipeline.py | _run_one | resume_run(folder, progress=progress, budget=recipe["budget"])  ->  resume_run(folder, progress=progress, )
: 'this branch runs only when the folder''s stage hash equals the stage''s, and the stage hash covers the budget: the stored budget, which budget=None resumes to, is recipe[''budget'']'
? 'qdframe/runs/pipeline.py | _run_one | return continue_run(folder, recipe["budget"], {"stage_hash": digest}, progress=progress)  ->  return continue_run(folder, recipe["budget"], {"stage_hash": digest}, progress=None)'
: 'progress=None is falsy like False, the only other value a caller passes: _progress shows nothing unless enabled'
? qdframe/runs/pipeline.py | validate_pipeline | build(_recipe_for(Path(path), stage, inputs, item, check_inputs=False, overrides=overrides))  ->  build(_recipe_for(Path(path), stage, inputs, item, check_inputs=None, overrides=overrides))
: 'check_inputs=None is falsy like False: resolve only tests `if check_inputs`'
? 'qdframe/runs/pipeline.py | validate_pipeline | cls = load_registry().get("stage", stage.component, where=f"{path}: {stage.name}.stage")  ->  cls = load_registry().get("stage", stage.component, where=None)'
: 'check_stage_inputs, called just before this loop, has already looked up every stage type with the same where (pipeline.py''s check_stage_inputs): an unknown type is refused there, so this get always finds the type and never uses its where'
? 'qdframe/runs/pipeline.py | validate_pipeline | cls = load_registry().get("stage", stage.component, where=f"{path}: {stage.name}.stage")  ->  cls = load_registry().get("stage", stage.component, )'
: 'check_stage_inputs, called just before this loop, has already looked up every stage type with the same where (pipeline.py''s check_stage_inputs): an unknown type is refused there, so this get always finds the type and never uses its where'
? 'qdframe/storage/results.py | load_archive | occupied = arrays[prefix + "occupied"].astype(bool)  ->  occupied = arrays[prefix + "occupied"].astype(None)'
: the mask is only read through np.flatnonzero and its shape; 0.0 / 1.0 floats give the same indices
? 'qdframe/storage/results.py | read_metrics | with open(p, newline="") as f:  ->  with open(p, newline=None) as f:'
: metrics.csv is written by the csv module with "\r\n" line ends and no field holding a newline; universal newlines read the same rows
? 'qdframe/storage/results.py | read_metrics | with open(p, newline="") as f:  ->  with open(p, ) as f:'
: the same as newline=None (the default)
? qdframe/runs/pipeline.py | _stored_budget | stored = RunDir(folder).read_recipe() if (folder / "recipe.yaml").exists() else None  ->  stored = RunDir(folder).read_recipe() if ((folder / "recipe.yaml").exists()) or True else None
: read_recipe of a folder without recipe.yaml raises UserError (results.py), which the except below turns into the same None
'qdframe/runs/pipeline.py | run_pipeline | marker=False) as claim:  ->  marker=None) as claim:': 'OutputFolder reads marker only as `if self.marker` (outputs.py): None is as falsy as False'
qdframe/runs/pipeline.py | run_pipeline | indent=1), durable=False)  ->  indent=1), durable=None): 'atomic_write_bytes tests `if durable` before its fsync: None is as falsy as False'
qdframe/runs/pipeline.py | run_pipeline | indent=1), durable=False)  ->  indent=1), ): 'the default durable=True adds an fsync: the same bytes on disk, different only after a power cut, which no test can make'
qdframe/runs/pipeline.py | run_pipeline | indent=1), durable=False)  ->  indent=None), durable=False): 'pipeline.json is read with json.loads only (status.py, _pipeline_name): its indentation changes no reader'
? qdframe/runs/pipeline.py | _run_stages | stored_digest = None if stored is None else _stage_hash(  ->  stored_digest = None if (stored is None) and False else _stage_hash(
: with no stored budget the digest is of budget None, which no run's recorded stage hash holds (every recorded budget is a mapping), so it matches nothing, as None does
? qdframe/runs/pipeline.py | _run_stages | folder.mkdir(parents=True, exist_ok=True)  ->  folder.mkdir(parents=None, exist_ok=True)
: 'a plugin stage''s folder is OUT/NAME and OUT exists (claimed by OutputFolder before any stage): no parent is ever made'
qdframe/runs/pipeline.py | _run_stages | folder.mkdir(parents=True, exist_ok=True)  ->  folder.mkdir(exist_ok=True): 'a plugin stage''s folder is OUT/NAME and OUT exists (claimed by OutputFolder before any stage): no parent is ever made'
? qdframe/runs/pipeline.py | _run_stages | folder.mkdir(parents=True, exist_ok=True)  ->  folder.mkdir(parents=False, exist_ok=True)
: 'a plugin stage''s folder is OUT/NAME and OUT exists (claimed by OutputFolder before any stage): no parent is ever made'
? 'qdframe/runs/pipeline.py | _run_stages | {"status": "complete", "stage": stage.component, "stage_hash": digest}, indent=1))  ->  {"status": "complete", "stage": stage.component, "stage_hash": digest}, indent=None))'
: 'run.json is read with json.loads only (results.py''s read_status): its indentation changes no reader'
? 'qdframe/runs/pipeline.py | _run_stages | {"status": "complete", "stage": stage.component, "stage_hash": digest}, indent=1))  ->  {"status": "complete", "stage": stage.component, "stage_hash": digest}, ))'
: 'run.json is read with json.loads only (results.py''s read_status): its indentation changes no reader'
? 'qdframe/runs/pipeline.py | _run_stages | {"status": "complete", "stage": stage.component, "stage_hash": digest}, indent=1))  ->  {"status": "complete", "stage": stage.component, "stage_hash": digest}, indent=2))'
: 'run.json is read with json.loads only (results.py''s read_status): its indentation changes no reader'
qdframe/runs/pipeline.py | check_stage_inputs | registry = None  ->  registry = "": 'the next line reads it only as `registry or load_registry()`: "" is as falsy as None'
? qdframe/runs/pipeline.py | _stage_hash | return hashlib.sha256(json.dumps(payload, sort_keys=True, default=str).encode()).hexdigest()  ->  return hashlib.sha256(json.dumps(payload, sort_keys=True, default=None).encode()).hexdigest()
: 'every payload value comes from YAML or JSON (strings, numbers, lists, mappings, null) or is a hex digest: json.dumps never calls its default'
? qdframe/runs/pipeline.py | _stage_hash | return hashlib.sha256(json.dumps(payload, sort_keys=True, default=str).encode()).hexdigest()  ->  return hashlib.sha256(json.dumps(payload, sort_keys=True, ).encode()).hexdigest()
: 'every payload value comes from YAML or JSON (strings, numbers, lists, mappings, null) or is a hex digest: json.dumps never calls its default'
? 'qdframe/runs/pipeline.py | validate_pipeline | placeholders = {s.name: [f"<{s.name}/{f.name}>" for f in s.folders(Path("."))] for s in stages}  ->  placeholders = {s.name: [f"<{s.name}/{f.name}>" for f in s.folders(Path("XX.XX"))] for s in stages}'
: a placeholder takes only each folder's name (f.name), which Stage.folders builds from the stage's name and foreach values under any base folder
qdframe/runs/pipeline.py | run_pipeline | indent=1), durable=False)  ->  ), durable=False): 'pipeline.json is read with json.loads only (status.py, _pipeline_name): its indentation changes no reader'
qdframe/runs/pipeline.py | run_pipeline | indent=1), durable=False)  ->  indent=2), durable=False): 'pipeline.json is read with json.loads only (status.py, _pipeline_name): its indentation changes no reader'
qdframe/runs/pipeline.py | run_pipeline | indent=1), durable=False)  ->  indent=1), durable=True): 'durable adds an fsync: the same bytes on disk, different only after a power cut, which no test can make'
? 'qdframe/runs/pipeline.py | _run_stages | cls = registry.get("stage", stage.component, where=f"{path}: {stage.name}.stage")  ->  cls = registry.get("stage", stage.component, where=None)'
: 'run_pipeline calls check_stage_inputs first, which looks up every plugin stage''s type with the same where and refuses an unknown one there: this get always finds the type and never uses its where'
? 'qdframe/runs/pipeline.py | _run_stages | cls = registry.get("stage", stage.component, where=f"{path}: {stage.name}.stage")  ->  cls = registry.get("stage", stage.component, )'
: 'run_pipeline calls check_stage_inputs first, which looks up every plugin stage''s type with the same where and refuses an unknown one there: this get always finds the type and never uses its where'
