#version 120

uniform vec4 Globals[12];
varying vec3 v_TEXCOORD0;
varying vec3 v_TEXCOORD1;

void main()
{
    float _142 = 1.0 - abs(dot(normalize(v_TEXCOORD0), normalize(v_TEXCOORD1)));
    gl_FragData[0] = vec4((Globals[9].xyz * (0.25 * normalize(v_TEXCOORD0).y + 0.75)) + vec3(Globals[10].x * _142), clamp(Globals[10].x * _142 + Globals[9].w, 0.0, 1.0));
}

