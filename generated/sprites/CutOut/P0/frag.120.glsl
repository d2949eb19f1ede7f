#version 120

uniform vec4 Globals[10];
uniform sampler2D TextureSampler;

varying vec4 v_COLOR0;
varying vec2 v_TEXCOORD0;

void main()
{
    vec4 _169 = texture2D(TextureSampler, v_TEXCOORD0);
    float _187 = (Globals[2].x * (1.0 - smoothstep(0.4000000059604644775390625, 1.0, length((v_TEXCOORD0 - Globals[1].xy) / (Globals[1].zw * 1.0))))) * v_COLOR0.w;
    if (!((clamp(_187, 0.0, 1.0) * 255.0) > 96.0))
    {
        discard;
    }
    gl_FragData[0] = vec4((Globals[0].xyz * _169.xyz) * v_COLOR0.xyz, _187);
}

