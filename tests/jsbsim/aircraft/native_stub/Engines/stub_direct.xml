<?xml version="1.0"?>
<direct name="stub_direct">
</direct>
