float4 tint;
/* this comment
   never ends
float4 PS() : COLOR { return tint; }
