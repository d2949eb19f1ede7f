#version 120

uniform vec4 Globals[32];
uniform sampler2D sceneSampler;

varying vec2 v_TEXCOORD0;

void main()
{
    gl_FragData[0] = clamp((texture2D(sceneSampler, v_TEXCOORD0) - vec4(Globals[0].x)) / vec4(1.0 - Globals[0].x), vec4(0.0), vec4(1.0));
}

